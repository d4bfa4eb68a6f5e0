// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Golden frames: the real binary renders small frames of the demo data (OSMesa) and each is
// compared with golden_images/<case>.png. Thresholds (per channel, values in 0..1):
//   a pixel fails above kFail = 0.02 (5/255); at most kFailPercent = 0.2% of pixels may fail, and
//   no pixel may differ by more than kHardFail = 0.5.
// llvmpipe is deterministic for one Mesa build, so here frames match exactly; the tolerance
// absorbs antialiased edges moving by a sample under another Mesa/LLVM or CPU vector width,
// while a missing shadow, bone, sky or a moved camera changes thousands of pixels by far more.
// On failure the actual frame and a diff (|a - b| x 4) go to <build>/test_output/. Run
// scripts/update-goldens (MOCAP_UPDATE_GOLDENS=1) to accept new frames.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/srgb.h"
#include "io/image_compare.h"
#include "io/image_file.h"
#include "test_support.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

constexpr double kFail = 0.02;
constexpr double kFailPercent = 0.2;
constexpr double kHardFail = 0.5;

int RunCli(const std::string& args) {
    const std::string cmd = std::string("'") + MOCAP_BINARY + "' " + args + " -q";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

using testing::Slurp;

// Built by appending: GCC 12 reports a false -Wrestrict on the equivalent operator+ chain.
std::string Demo(const char* clip) {
    std::string s = "'";
    s += testing::DataDir();
    s += "/skeleton.asf' '";
    s += testing::DataDir();
    s += "/";
    s += clip;
    s += ".amc'";
    return s;
}

struct GoldenCase {
    const char* name;
    const char* clip;
    const char* flags;
};

class Golden : public ::testing::TestWithParam<GoldenCase> {};

// Compares `actual` with golden_images/<name>.png (or, with MOCAP_UPDATE_GOLDENS=1, replaces it).
void CheckGolden(const std::string& name, const std::string& actual) {
    const std::string out_dir = std::string(MOCAP_TEST_OUTPUT);
    const std::string golden = std::string(MOCAP_GOLDEN_DIR) + "/" + name + ".png";
    const char* update = std::getenv("MOCAP_UPDATE_GOLDENS");
    if (update && std::string(update) == "1") {
        const bool changed = !fs::exists(golden) || Slurp(golden) != Slurp(actual);
        fs::copy_file(actual, golden, fs::copy_options::overwrite_existing);
        std::printf("%s %s\n", changed ? "updated" : "unchanged", golden.c_str());
        return;
    }
    ASSERT_TRUE(fs::exists(golden)) << golden << " is missing: run scripts/update-goldens";
    io::CompareThresholds t;
    t.fail = kFail;
    t.fail_percent = kFailPercent;
    t.hard_fail = kHardFail;
    auto r = io::CompareImageFiles(golden, actual, t);
    ASSERT_TRUE(r) << r.error().ToString();
    ASSERT_TRUE(r->same_size);
    if (!r->passed) {
        const std::string diff = out_dir + "/" + name + ".diff.png";
        (void)io::WriteDiffImage(golden, actual, diff);
        ADD_FAILURE() << name << ": " << r->failing_pixels << " pixels (" << r->failing_percent
                      << "%) over " << kFail << ", max error " << r->max_error << " at ("
                      << r->max_x << ", " << r->max_y << "); see " << actual << " and " << diff;
    }
}

std::string ActualPath(const std::string& name) {
    const std::string out_dir = std::string(MOCAP_TEST_OUTPUT);
    fs::create_directories(out_dir);
    const std::string actual = out_dir + "/" + name + ".actual.png";
    fs::remove(actual);
    return actual;
}

TEST_P(Golden, MatchesTheGoldenFrame) {
    const GoldenCase& c = GetParam();
    const std::string actual = ActualPath(c.name);
    ASSERT_EQ(RunCli("render " + Demo(c.clip) + " --width 320 --height 180 " + c.flags + " -o '" +
                     actual + "'"),
              0);
    CheckGolden(c.name, actual);
}

// Image inputs: an equirectangular EXR sky (blue above, warm below) and a tiled floor texture,
// both made here with OpenImageIO, so the golden needs no files outside the repository.
TEST(GoldenImages, PanoramaSkyAndTexturedFloor) {
    const std::string dir = testing::ScratchDir("golden_images_inputs");
    OIIO::ImageBuf pano(OIIO::ImageSpec(256, 128, 3, OIIO::TypeDesc::HALF));
    const float top[3] = {0.08f, 0.22f, 0.70f}, bottom[3] = {0.60f, 0.45f, 0.30f};
    OIIO::ImageBufAlgo::fill(pano, top, top, bottom, bottom);
    ASSERT_TRUE(pano.write(dir + "/sky.exr"));
    OIIO::ImageBuf floor(OIIO::ImageSpec(128, 128, 3, OIIO::TypeDesc::UINT8));
    const float a[3] = {0.62f, 0.45f, 0.30f}, b[3] = {0.50f, 0.34f, 0.20f};
    OIIO::ImageBufAlgo::checker(floor, 16, 16, 1, a, b);
    ASSERT_TRUE(floor.write(dir + "/floor.png"));
    const std::string actual = ActualPath("panorama_sky_textured_floor");
    ASSERT_EQ(
        RunCli("render " + Demo("throw") + " --width 320 --height 180 --frame 55 --sky '" + dir +
               "/sky.exr' --floor '" + dir + "/floor.png' --floor-tile 1.5 -o '" + actual + "'"),
        0);
    CheckGolden("panorama_sky_textured_floor", actual);
}

// The built-in demo scene (several actors, each with its own warp and colour, balls in
// flight): data/scenes/demo.toml at output frame 75.
TEST(GoldenImages, DemoScene) {
    const std::string actual = ActualPath("demo_scene");
    ASSERT_EQ(RunCli("render '" + testing::DataDir() +
                     "/scenes/demo.toml' --width 320 --height 180 --frame 75 -o '" + actual + "'"),
              0);
    CheckGolden("demo_scene", actual);
}

// A report still: a 3x2 contact sheet of the throw in 2x slow motion, evenly spaced frames
// captioned with their output frame, output time and source time (DejaVu Sans via OIIO).
TEST(GoldenImages, ContactSheet) {
    const std::string actual = ActualPath("contact_sheet");
    ASSERT_EQ(
        RunCli("render " + Demo("throw") +
               " --speed 0.5 --width 192 --height 108 --contact-sheet 3x2 -o '" + actual + "'"),
        0);
    CheckGolden("contact_sheet", actual);
}

// Original against warped in two viewports, with the burn-in caption: 4x slow motion, output
// frame 240 (source 2.0 s: the warped ball just thrown; the original already finished).
TEST(GoldenImages, SideBySideWithBurnIn) {
    const std::string actual = ActualPath("side_by_side_burn_in");
    ASSERT_EQ(RunCli("render " + Demo("throw") +
                     " --speed 0.25 --side-by-side --burn-in --frame 240 --width 640 --height 180 "
                     "-o '" +
                     actual + "'"),
              0);
    CheckGolden("side_by_side_burn_in", actual);
}

INSTANTIATE_TEST_SUITE_P(
    Demo, Golden,
    ::testing::Values(
        // The throw at release, default fit camera and day sky: shadow, ball, floor, sky.
        GoldenCase{"throw_release_day", "throw", "--frame 55"},
        // The run under the follow rig at dusk (low sun, long shadow).
        GoldenCase{"run_follow_dusk", "run",
                   "--frame 30 --camera follow --sky dusk --release never"},
        // The ball in flight under 4x slow motion, seen from the side: released at source
        // frame 221 (found automatically), 0.24 s into its flight at output frame 250.
        GoldenCase{"throw_slowmo_flight", "throw", "--speed 0.25 --frame 250 --azimuth 90"},
        // Original against warped: half speed, with the unwarped motion as a translucent ghost
        // beside it (its ball already thrown; the warped thrower's still in the hand).
        GoldenCase{"throw_ghost", "throw",
                   "--speed 0.5 --frame 110 --ghost --ghost-offset 1.2,0,0 --camera orbit "
                   "--azimuth 60 --distance 4.5"},
        // The studio sky with an orbit camera from the side.
        GoldenCase{"throw_orbit_studio", "throw",
                   "--frame 40 --camera orbit --azimuth 80 --distance 4 --sky studio"},
        // A warped frame: four times slower, the same release moment at output frame 221.
        GoldenCase{"throw_slowmo_release", "throw", "--speed 0.25 --frame 221"},
        // Hardware 4x multisampling (the fine mesh) instead of analytic edges.
        GoldenCase{"throw_orbit_msaa4", "throw",
                   "--frame 40 --camera orbit --azimuth 200 --distance 3.5 --aa msaa4"},
        // A fixed look-at camera, no antialiasing.
        GoldenCase{"run_lookat_noaa", "run",
                   "--frame 12 --camera lookat --eye 3.5,1.4,4.5 --target 0,0.9,1.6 --aa none"}),
    [](const ::testing::TestParamInfo<GoldenCase>& p) { return std::string(p.param.name); });

// Frames are pure functions of the scene and the frame index.
TEST(Determinism, SameFrameTwiceIsByteIdentical) {
    const std::string dir = testing::ScratchDir("determinism_twice");
    ASSERT_EQ(RunCli("render " + Demo("throw") + " --width 160 --height 90 --frame 60 -o '" + dir +
                     "/a.png'"),
              0);
    ASSERT_EQ(RunCli("render " + Demo("throw") + " --width 160 --height 90 --frame 60 -o '" + dir +
                     "/b.png'"),
              0);
    EXPECT_EQ(Slurp(dir + "/a.png"), Slurp(dir + "/b.png"));
}

// With a fixed camera (the default fit rig) frames after the first reuse the cached background
// and redraw only what changed; each must still equal the frame rendered on its own.
TEST(Determinism, CachedBackgroundFramesEqualFramesRenderedAlone) {
    const std::string dir = testing::ScratchDir("determinism_cached");
    const std::string base = "render " + Demo("throw") + " --width 200 --height 120 ";
    ASSERT_EQ(RunCli(base + "--frames 40:70 -o '" + dir + "/seq_%04d.png'"), 0);
    for (int f : {41, 55, 69}) {
        char name[32];
        std::snprintf(name, sizeof(name), "/alone_%04d.png", f);
        ASSERT_EQ(RunCli(base + "--frame " + std::to_string(f) + " -o '" + dir + name + "'"), 0);
        char seq[32];
        std::snprintf(seq, sizeof(seq), "/seq_%04d.png", f);
        EXPECT_EQ(Slurp(dir + name), Slurp(dir + seq)) << "frame " << f;
    }
}

TEST(Determinism, RangesRenderedApartEqualTheWholeSequence) {
    const std::string dir = testing::ScratchDir("determinism_ranges");
    const std::string base = "render " + Demo("run") + " --width 160 --height 90 --camera follow ";
    // A missing output folder is an output error (exit 4), found before any rendering.
    ASSERT_EQ(RunCli(base + "--frames 10:16 -o '" + dir + "/whole/%04d.png'"), 4);
    fs::create_directories(dir + "/whole");
    fs::create_directories(dir + "/parts");
    ASSERT_EQ(RunCli(base + "--frames 10:16 -o '" + dir + "/whole/%04d.png'"), 0);
    ASSERT_EQ(RunCli(base + "--frames 10:13 -o '" + dir + "/parts/####.png'"), 0);
    ASSERT_EQ(RunCli(base + "--frames 13:16 -o '" + dir + "/parts/%04d.png'"), 0);
    ASSERT_EQ(RunCli(base + "--frame 14 -o '" + dir + "/alone.png'"), 0);
    for (int f = 10; f < 16; ++f) {
        char name[16];
        std::snprintf(name, sizeof(name), "/%04d.png", f);
        ASSERT_TRUE(fs::exists(dir + "/whole" + name)) << name;
        EXPECT_EQ(Slurp(dir + "/whole" + name), Slurp(dir + "/parts" + name)) << name;
    }
    EXPECT_EQ(Slurp(dir + "/alone.png"), Slurp(dir + "/whole/0014.png"));
}

// OpenEXR output is linear half float: its values are the PNG's with the sRGB curve undone.
TEST(ExrOutput, IsLinearHalfFloat) {
    const std::string dir = testing::ScratchDir("exr_output");
    const std::string args = "render " + Demo("throw") + " --width 160 --height 90 --frame 55 ";
    ASSERT_EQ(RunCli(args + "-o '" + dir + "/f.exr'"), 0);
    ASSERT_EQ(RunCli(args + "-o '" + dir + "/f.png'"), 0);
    OIIO::ImageBuf exr(dir + "/f.exr");
    ASSERT_TRUE(exr.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << exr.geterror();
    EXPECT_EQ(exr.nativespec().format, OIIO::TypeDesc::HALF);
    auto png = io::ReadImage(dir + "/f.png");
    ASSERT_TRUE(png);
    std::vector<double> errors;
    for (int y = 0; y < 90; y += 7) {
        for (int x = 0; x < 160; x += 7) {
            float linear[4];
            exr.getpixel(x, y, linear, 4);
            const std::uint8_t* p = png->data() + (y * 160 + x) * 4;
            for (int c = 0; c < 3; ++c) {
                const double expected = core::SrgbToLinear(p[c] / 255.0);
                errors.push_back(std::abs(expected - linear[c]));
            }
        }
    }
    ASSERT_GT(errors.size(), 500u);
    std::sort(errors.begin(), errors.end());
    // Away from edges only 8-bit quantisation separates them; on antialiased edges the float
    // target resolves in linear light and the sRGB one after encoding, so a few samples differ.
    EXPECT_LT(errors[errors.size() * 95 / 100], 0.005);
}

// A scene file renders what the same flags render, and a flag overrides the file's key.
TEST(SceneFile, EqualsTheFlagsAndFlagsOverrideIt) {
    const std::string dir = testing::ScratchDir("scene_file");
    {
        std::ofstream toml(dir + "/scene.toml");
        toml << "[actor]\nskeleton = \"" << testing::DataDir() << "/skeleton.asf\"\n"
             << "motion = \"" << testing::DataDir() << "/throw.amc\"\n"
             << "[output]\npath = \"from_file.png\"\nwidth = 160\nheight = 90\nframe = 60\n"
             << "[camera]\nrig = \"orbit\"\nazimuth = 70\ndistance = 3.2\n"
             << "[sky]\npreset = \"dusk\"\n[warp]\nsteps = [{ speed = 0.5 }]\n";
    }
    ASSERT_EQ(RunCli("render '" + dir + "/scene.toml'"), 0);
    // The scene's settings as flags, for frame `frame` into `file`.
    auto with_flags = [&](int frame, const std::string& file) {
        return RunCli("render " + Demo("throw") +
                      " --width 160 --height 90 --camera orbit --azimuth 70 --distance 3.2 "
                      "--sky dusk --speed 0.5 --frame " +
                      std::to_string(frame) + " -o '" + dir + "/" + file + "'");
    };
    ASSERT_EQ(with_flags(60, "from_flags.png"), 0);
    EXPECT_EQ(Slurp(dir + "/from_file.png"), Slurp(dir + "/from_flags.png"));
    ASSERT_EQ(RunCli("render '" + dir + "/scene.toml' --sky dusk --frame 61 -o '" + dir +
                     "/overridden.png'"),
              0);
    EXPECT_NE(Slurp(dir + "/overridden.png"), Slurp(dir + "/from_file.png"));
    ASSERT_EQ(with_flags(61, "frame61.png"), 0);
    EXPECT_EQ(Slurp(dir + "/overridden.png"), Slurp(dir + "/frame61.png"));
}

// Every example scene shipped in data/scenes renders (flags override its output).
TEST(SceneFile, ShippedExamplesRender) {
    const std::string dir = testing::ScratchDir("scene_file_examples");
    int scenes = 0;
    for (const auto& entry : fs::directory_iterator(testing::DataDir() + "/scenes")) {
        if (entry.path().extension() != ".toml") continue;
        ++scenes;
        const std::string out = dir + "/" + entry.path().stem().string() + ".png";
        EXPECT_EQ(RunCli("render '" + entry.path().string() +
                         "' --width 160 --height 90 --frame 0 -o '" + out + "'"),
                  0)
            << entry.path();
        EXPECT_TRUE(fs::exists(out)) << entry.path();
    }
    EXPECT_GE(scenes, 4);
}

TEST(SceneFile, ErrorsNameTheLine) {
    const std::string dir = testing::ScratchDir("scene_file_errors");
    std::ofstream(dir + "/typo.toml") << "[actor]\nskeleton = \"a.asf\"\nmotion = \"b.amc\"\n"
                                         "[camera]\nazimuht = 3\n";
    const std::string cmd = std::string("'") + MOCAP_BINARY + "' render '" + dir +
                            "/typo.toml' 2> '" + dir + "/err.txt'";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WEXITSTATUS(status), 3);
    std::string expected = "error: ";  // built by appending (GCC 12 -Wrestrict false positive)
    expected += dir;
    expected += "/typo.toml:5:1: unknown key 'azimuht' in [camera]\n";
    EXPECT_EQ(Slurp(dir + "/err.txt"), expected);
    std::ofstream(dir + "/negative.toml") << "[actor]\nskeleton = \"a.asf\"\nmotion = \"b.amc\"\n"
                                             "[camera]\ndistance = -2\n";
    const std::string cmd2 = std::string("'") + MOCAP_BINARY + "' render '" + dir +
                             "/negative.toml' 2> '" + dir + "/err2.txt'";
    EXPECT_EQ(WEXITSTATUS(std::system(cmd2.c_str())), 3);
    EXPECT_NE(Slurp(dir + "/err2.txt")
                  .find("negative.toml:5:12: [camera] distance is -2 "
                        "(expected a number from 1e-06 to"),
              std::string::npos)
        << Slurp(dir + "/err2.txt");
}

}  // namespace
}  // namespace mocap
