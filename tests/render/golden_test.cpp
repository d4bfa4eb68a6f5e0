// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Golden frames: the real binary renders frames of the demo data (OSMesa), framed so that the
// figure fills most of the frame height, through `mocap-render golden check` (the workflow users
// have), against golden_images/<case>.png.
//
// Thresholds (per channel, values in 0..1) are golden_images/goldens.toml's, set from measurement
// (scripts/golden-spread): across the llvmpipe variants this Mesa build can be made to run, OSMesa
// and EGL, 0 to 7 raster threads, 128- and 256-bit vectors and the JIT limited to AVX give
// byte-identical frames; limited to SSE4.1 or SSE2 (a CPU without AVX) up to 25 pixels of a
// golden move, isolated antialiased edge pixels, the largest by 0.28; with SSE disabled
// altogether (no x86-64 CPU lacks it) 65 pixels and 0.37. So a pixel fails above fail = 0.004
// (one 8-bit step passes), at most failpercent = 0.08% of the pixels may fail (46 of 320x180:
// about twice the measured 25), and no pixel may differ by more than hardfail = 0.5. The
// Perturbed test below proves that these still catch what a user would notice, with every golden
// framed so that the figure is large.
//
// On failure `golden check` prints each frame's figures and the renderer beside the goldens', and
// its HTML report (expected, actual, difference) is under <build>/test_output/<case>.report/.
// Run scripts/update-goldens (MOCAP_UPDATE_GOLDENS=1: `golden update`) to accept new frames,
// after looking at them. MOCAP_GOLDEN_FLAGS (e.g. "--gl egl") is appended to every render, for
// measuring the spread.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "compare/golden_store.h"
#include "core/srgb.h"
#include "io/image_compare.h"
#include "io/image_file.h"
#include "test_support.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

int RunCli(const std::string& args) {
    std::string cmd = std::string("'") + MOCAP_BINARY + "' " + args + " -q";
    if (const char* extra = std::getenv("MOCAP_GOLDEN_FLAGS")) cmd += std::string(" ") + extra;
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

// The image inputs of the panorama case, made here with OpenImageIO so that the golden needs no
// files outside the repository: an equirectangular EXR sky (blue above, warm below) and a tiled
// floor texture. Returns their folder.
std::string ImageInputs() {
    static const std::string dir = [] {
        // One folder per process: CTest runs each test in its own process, several at once, and
        // a shared folder was removed under another test's feet.
        const std::string d =
            testing::ScratchDir("golden_images_inputs_" + std::to_string(getpid()));
        OIIO::ImageBuf pano(OIIO::ImageSpec(256, 128, 3, OIIO::TypeDesc::HALF));
        const float top[3] = {0.08f, 0.22f, 0.70f}, bottom[3] = {0.60f, 0.45f, 0.30f};
        OIIO::ImageBufAlgo::fill(pano, top, top, bottom, bottom);
        EXPECT_TRUE(pano.write(d + "/sky.exr"));
        OIIO::ImageBuf floor(OIIO::ImageSpec(128, 128, 3, OIIO::TypeDesc::UINT8));
        const float a[3] = {0.62f, 0.45f, 0.30f}, b[3] = {0.50f, 0.34f, 0.20f};
        OIIO::ImageBufAlgo::checker(floor, 16, 16, 1, a, b);
        EXPECT_TRUE(floor.write(d + "/floor.png"));
        return d;
    }();
    return dir;
}

struct GoldenCase {
    const char* name;
    // "throw" or "run" (the demo clip with data/skeleton.asf), or a scene file under data/.
    const char* input;
    // The render's flags; {inputs} is ImageInputs().
    const char* flags;
    bool ball_in_view = true;  // the Perturbed test recolours it
};

bool IsScene(const GoldenCase& c) {
    return std::string(c.input).find(".toml") != std::string::npos;
}

std::string Flags(const GoldenCase& c) {
    return std::regex_replace(c.flags, std::regex("\\{inputs\\}"), ImageInputs());
}

// The case's input: the demo clip's two files or the scene file, shell-quoted.
std::string Input(const GoldenCase& c) {
    if (!IsScene(c)) return Demo(c.input);
    std::string s = "'";  // built by appending (GCC 12 -Wrestrict false positive)
    s += testing::DataDir();
    s += "/";
    s += c.input;
    s += "'";
    return s;
}

// The arguments of `render` for the case from `input` (default: its own), writing to `out`.
std::string RenderArgs(const GoldenCase& c, const std::string& out, const std::string& extra = "",
                       const std::string& input = "") {
    std::string s = "render ";
    s += input.empty() ? Input(c) : input;
    s += " ";
    s += Flags(c);
    s += " ";
    s += extra;
    s += " -o '";
    s += out;
    s += "'";
    return s;
}

std::string OutputDir() {
    const std::string dir = std::string(MOCAP_TEST_OUTPUT);
    fs::create_directories(dir);
    return dir;
}

std::string GoldenPath(const GoldenCase& c) {
    return std::string(MOCAP_GOLDEN_DIR) + "/" + c.name + ".png";
}

// The thresholds golden_images/goldens.toml sets for the case.
io::CompareThresholds GoldenThresholds(const GoldenCase& c) {
    auto index = compare::ReadGoldenIndex(MOCAP_GOLDEN_DIR);
    EXPECT_TRUE(index) << index.error().ToString();
    return index ? index->For(c.name).Resolve().pixels : io::CompareThresholds{};
}

// Runs `golden check` on the case (its own input, or `input`), which must pass; with
// MOCAP_UPDATE_GOLDENS=1 `golden update` instead. Prints one "spread NAME: ..." line
// (scripts/golden-spread reads them) from the check's JSON report.
void CheckGolden(const GoldenCase& c, const std::string& input = "") {
    const char* update = std::getenv("MOCAP_UPDATE_GOLDENS");
    const bool updating = update && std::string(update) == "1";
    const std::string base = OutputDir() + "/" + c.name;
    fs::remove_all(base + ".report");  // this run's report only
    // fmt, not operator+: GCC 12 reports a false -Wrestrict on the equivalent chain.
    std::string args =
        fmt::format("golden {} {} {} --goldens '{}' --name {}", updating ? "update" : "check",
                    input.empty() ? Input(c) : input, Flags(c), MOCAP_GOLDEN_DIR, c.name);
    if (!updating) args += fmt::format(" --json '{0}.json' --html '{0}.report'", base);
    args += fmt::format(" > '{}.txt'", base);
    const int rc = RunCli(args);
    const std::string text = Slurp(base + ".txt");
    if (updating) {
        std::printf("%s", text.c_str());
        EXPECT_EQ(rc, 0) << text;
        return;
    }
    const auto report = nlohmann::json::parse(Slurp(base + ".json"), nullptr, false);
    ASSERT_FALSE(report.is_discarded()) << text;
    const auto& frames = report["comparisons"][0]["frames"];
    ASSERT_EQ(frames.size(), 1u) << text;
    if (frames[0].contains("failing_pixels")) {
        std::printf("spread %s: %lld pixels over %g, max error %g\n", c.name,
                    frames[0]["failing_pixels"].get<long long>(),
                    report["comparisons"][0]["thresholds"]["fail"].get<double>(),
                    frames[0]["max_error"].get<double>());
    }
    EXPECT_EQ(rc, 0) << text << "see " << base << ".report/index.html";
}

// A fresh path under <build>/test_output for one of the case's images.
std::string FreshPath(const GoldenCase& c, const std::string& what) {
    const std::string path = OutputDir() + "/" + c.name + "." + what + ".png";
    fs::remove(path);
    return path;
}

const GoldenCase kGoldenCases[] = {
    // The throw at release under the follow rig, day sky: shadow, ball, floor, sky.
    {"throw_release_day", "throw",
     "--width 320 --height 180 --ball --frame 55 --camera follow --distance 4.4 --elevation 14 "
     "--azimuth 60"},
    // The run at dusk (low sun, long shadow), the ball carried.
    {"run_follow_dusk", "run",
     "--width 320 --height 180 --ball --frame 36 --camera follow --distance 4.6 --elevation 8 "
     "--sky dusk "
     "--release never"},
    // The ball in flight under 4x slow motion, seen from the side: released at source frame 221
    // (found automatically, output frame 221), 0.11 s into its flight at output frame 234.
    {"throw_slowmo_flight", "throw",
     "--width 320 --height 180 --ball --speed 0.25 --frame 234 --camera follow --azimuth 90 "
     "--distance 5.5 --elevation 2"},
    // Original against warped: half speed, with the unwarped motion as a translucent ghost
    // beside it (its ball already thrown; the warped thrower's still in the hand).
    {"throw_ghost", "throw",
     "--width 320 --height 180 --ball --speed 0.5 --frame 110 --ghost --ghost-offset 1.2,0,0 "
     "--camera orbit --azimuth 60 --distance 4.5"},
    // The studio sky with an orbit camera from the side.
    {"throw_orbit_studio", "throw",
     "--width 320 --height 180 --ball --frame 40 --camera orbit --azimuth 80 --distance 5 --sky "
     "studio"},
    // A warped frame: four times slower, the release moment at output frame 221.
    {"throw_slowmo_release", "throw",
     "--width 320 --height 180 --ball --speed 0.25 --frame 221 --camera follow --distance 3.6 "
     "--azimuth 20"},
    // Hardware 4x multisampling (the fine mesh) instead of analytic edges.
    {"throw_follow_msaa4", "throw",
     "--width 320 --height 180 --ball --frame 40 --camera follow --azimuth 200 --distance 4.2 "
     "--aa msaa4"},
    // A fixed look-at camera, no antialiasing.
    {"run_lookat_noaa", "run",
     "--width 320 --height 180 --ball --frame 12 --camera lookat --eye 3.5,1.4,4.5 --target "
     "0,0.9,1.6 "
     "--aa none"},
    // Image inputs: the panorama sky and the textured floor of ImageInputs().
    {"panorama_sky_textured_floor", "throw",
     "--width 320 --height 180 --ball --frame 55 --camera follow --distance 4.4 --elevation 14 "
     "--azimuth 60 --sky '{inputs}/sky.exr' --floor '{inputs}/floor.png' --floor-tile 1.5"},
    // The built-in demo scene (several actors, each with its own warp and colour) at output
    // frame 30 from the front, where its own camera sees the throwers' backs: the real-speed
    // thrower (the first actor, whose ball the flags reach) and the 4x slow one with the ball
    // still in hand, the 2x one's ball just thrown (top left).
    // Its three balls cover 41 pixels at 320x180, under the thresholds' 0.08%: a recoloured
    // ball is the Perturbed test's to catch in the other cases.
    {"demo_scene", "scenes/demo.toml",
     "--width 320 --height 180 --frame 30 --camera orbit --target 0,1,0 --distance 6.5 "
     "--azimuth 15 --elevation 10",
     /*ball_in_view=*/false},
    // A report still: a 3x2 contact sheet of the throw in 2x slow motion, evenly spaced frames
    // captioned with their output frame, output time and source time (DejaVu Sans via OIIO).
    {"contact_sheet", "throw",
     "--width 192 --height 108 --ball --speed 0.5 --contact-sheet 3x2 --camera follow --distance "
     "4.4 "
     "--elevation 14 --azimuth 60"},
    // The look presets (spec/look_preset.h). Studio: the grey studio sky and floor.
    {"look_studio", "throw",
     "--width 320 --height 180 --ball --frame 40 --camera orbit --azimuth 40 --distance 4.5 "
     "--look studio"},
    // Report: the white page and neutral floor, full tints, and its trails (root, hands, feet
    // over the last second) and foot contacts, on the run under the follow rig.
    {"look_report_run", "run",
     "--width 320 --height 180 --frame 40 --camera follow --distance 4.6 --azimuth 80 "
     "--elevation 12 --look report",
     /*ball_in_view=*/false},
    // Trails and contacts on the day look: the hands over 0.8 s, the marks of the planted
    // feet, in a contact sheet (each cell its own source time's overlay).
    {"trail_contacts_sheet", "run",
     "--width 192 --height 108 --contact-sheet 3x2 --camera follow --distance 4.6 --azimuth 80 "
     "--elevation 12 --trail hands,root:0.8 --contacts",
     /*ball_in_view=*/false},
    // Original against warped in two viewports, with the burn-in caption: 4x slow motion, output
    // frame 240 (source 2.0 s: the warped thrower just released, the ball above the view; the
    // original already finished).
    {"side_by_side_burn_in", "throw",
     "--width 640 --height 180 --ball --speed 0.25 --side-by-side --burn-in --frame 240 --camera "
     "follow "
     "--distance 4.4 --elevation 14 --azimuth 60",
     /*ball_in_view=*/false},
};

std::string CaseName(const ::testing::TestParamInfo<GoldenCase>& p) { return p.param.name; }

class Golden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Golden, MatchesTheGoldenFrame) { CheckGolden(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Demo, Golden, ::testing::ValuesIn(kGoldenCases), CaseName);

// Each shared BVH file (tests read them from the reference folder and skip without it) at a
// moment where the figure is clearly posed, with no ball: the figure stands on the floor, the
// right way up (walk_normal.bvh is Z up), at its guessed unit's size.
const GoldenCase kBvhClips[] = {
    {"bvh_01_01", "bvh/01_01.bvh", "--width 320 --height 180 --frame 120"},
    {"bvh_walk_normal", "bvh/walk_normal.bvh", "--width 320 --height 180 --frame 100"},
    {"bvh_example", "bvh/example.bvh", "--width 320 --height 180 --frame 200"},
};

class BvhGolden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(BvhGolden, MatchesTheGoldenFrame) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const GoldenCase& c = GetParam();
    CheckGolden(c, "'" + dir + "/" + c.input + "'");
}

INSTANTIATE_TEST_SUITE_P(Shared, BvhGolden, ::testing::ValuesIn(kBvhClips), CaseName);

// Every example scene shipped in data/scenes, as shipped (its camera, sky, warp and layout), at
// a quarter of its size: a scene file that stops meaning what it did is caught here. Their
// figures are small (the frames are what the scenes make), so the Perturbed test covers the
// cases above instead.
const GoldenCase kShippedScenes[] = {
    {"scene_demo", "scenes/demo.toml", "--width 320 --height 180 --frame 75"},
    {"scene_contact_sheet", "scenes/contact_sheet.toml", "--width 192 --height 108"},
    {"scene_ghost_side_by_side", "scenes/ghost_side_by_side.toml",
     "--width 640 --height 180 --frame 240"},
    {"scene_throw_slowmo", "scenes/throw_slowmo.toml", "--width 320 --height 180 --frame 221"},
};

INSTANTIATE_TEST_SUITE_P(Shipped, Golden, ::testing::ValuesIn(kShippedScenes), CaseName);

TEST(SceneFile, EveryShippedSceneHasAGolden) {
    int scenes = 0;
    for (const auto& entry : fs::directory_iterator(testing::DataDir() + "/scenes")) {
        if (entry.path().extension() != ".toml") continue;
        ++scenes;
        const std::string input = "scenes/" + entry.path().filename().string();
        EXPECT_TRUE(std::any_of(std::begin(kShippedScenes), std::end(kShippedScenes),
                                [&](const GoldenCase& c) { return input == c.input; }))
            << input << " has no golden in kShippedScenes";
    }
    EXPECT_EQ(scenes, static_cast<int>(std::size(kShippedScenes)));
}

// --- Perturbed goldens: the thresholds catch what a user would notice ---------------------------

// The image at `path` changed by `edit` (on RGBA8 pixels), written to `out`.
void EditImage(const std::string& path, const std::string& out,
               const std::function<void(core::Image*)>& edit) {
    auto image = io::ReadImage(path);
    ASSERT_TRUE(image) << image.error().ToString();
    edit(&*image);
    ASSERT_TRUE(io::WriteImage(out, image->view()));
}

std::uint8_t* At(core::Image* image, int x, int y) {
    return image->data() + (static_cast<std::size_t>(y) * image->width() + x) * 4;
}

// A copy of the case's input as a scene file whose actors are drawn at opacity 0.999: visually
// the same figure, but translucent actors cast no shadow. Returns the arguments before the flags.
std::string ShadowlessInput(const GoldenCase& c, const std::string& dir) {
    std::string scene;
    if (IsScene(c)) {
        scene = Slurp(testing::DataDir() + "/" + c.input);
        scene = std::regex_replace(scene, std::regex("\"\\.\\./"),
                                   fmt::format("\"{}/", testing::DataDir()));
        scene = std::regex_replace(scene, std::regex("(^|\n)(\\[\\[?actor\\]\\]?)"),
                                   "$1$2\nopacity = 0.999");
    } else {
        scene = fmt::format(
            "[actor]\nskeleton = \"{0}/skeleton.asf\"\nmotion = \"{0}/{1}.amc\"\nopacity = 0.999\n",
            testing::DataDir(), c.input);
    }
    const std::string path = dir + "/" + c.name + ".shadowless.toml";
    std::ofstream(path) << scene;
    return "'" + path + "'";
}

struct Outcome {
    std::string what;
    io::CompareResult result;
};

class Perturbed : public ::testing::TestWithParam<GoldenCase> {
  protected:
    // Compares the perturbed image with the golden; it must fail the golden thresholds.
    void ExpectCaught(const std::string& what, const std::string& perturbed) {
        const io::CompareThresholds thresholds = GoldenThresholds(GetParam());
        auto r = io::CompareImageFiles(GoldenPath(GetParam()), perturbed, thresholds);
        ASSERT_TRUE(r) << r.error().ToString();
        std::printf("%-28s %-22s %6lld pixels over %g, max error %.3f\n", GetParam().name,
                    what.c_str(), r->failing_pixels, thresholds.fail, r->max_error);
        EXPECT_FALSE(r->passed) << what << " passes the golden thresholds: " << r->failing_pixels
                                << " pixels, max error " << r->max_error;
    }

    // Renders the case with `extra` flags (and `input` instead of its own, when given).
    std::string RenderVariant(const std::string& what, const std::string& extra,
                              const std::string& input = "") {
        const GoldenCase& c = GetParam();
        const std::string out = FreshPath(c, what);
        const std::string args = RenderArgs(c, out, extra, input);
        EXPECT_EQ(RunCli(args), 0) << args;
        return out;
    }
};

TEST_P(Perturbed, EveryPerturbationFails) {
    const GoldenCase& c = GetParam();
    const std::string golden = GoldenPath(c);
    ASSERT_TRUE(fs::exists(golden));

    // Every pixel brighter by 0.015 (4/255).
    const std::string brighter = FreshPath(c, "brighter");
    EditImage(golden, brighter, [](core::Image* image) {
        for (std::size_t i = 0; i < image->size_bytes(); ++i) {
            if (i % 4 != 3)
                image->data()[i] = static_cast<std::uint8_t>(std::min(255, image->data()[i] + 4));
        }
    });
    ExpectCaught("brightness +0.015", brighter);

    // The whole frame one pixel to the right.
    const std::string shifted = FreshPath(c, "shifted");
    EditImage(golden, shifted, [](core::Image* image) {
        for (int y = 0; y < image->height(); ++y) {
            for (int x = image->width() - 1; x > 0; --x)
                std::copy_n(At(image, x - 1, y), 4, At(image, x, y));
        }
    });
    ExpectCaught("shifted 1 pixel", shifted);

    // The ball recoloured from yellow to orange: its pixels are those that the render without
    // a ball lacks and that are yellow (red and green high, blue low); green drops by a quarter.
    const std::string no_ball = RenderVariant("no_ball", "--no-ball");
    auto without = io::ReadImage(no_ball);
    ASSERT_TRUE(without);
    int ball_pixels = 0;
    const std::string orange = FreshPath(c, "orange_ball");
    EditImage(golden, orange, [&](core::Image* image) {
        ASSERT_EQ(image->size_bytes(), without->size_bytes());
        for (std::size_t i = 0; i < image->size_bytes(); i += 4) {
            std::uint8_t* p = image->data() + i;
            const bool changed = !std::equal(p, p + 3, without->data() + i);
            if (changed && p[2] < 0.6 * p[1] && p[1] > 0.5 * p[0]) {
                p[1] = static_cast<std::uint8_t>(p[1] * 3 / 4);
                ++ball_pixels;
            }
        }
    });
    if (c.ball_in_view) {
        EXPECT_GT(ball_pixels, 40) << "the ball is not in view";
        ExpectCaught("ball yellow -> orange", orange);
    }

    // The actors' ground shadows removed.
    ExpectCaught("no actor shadow",
                 RenderVariant("shadowless", "", ShadowlessInput(c, OutputDir())));
    // The shadow map (now the body's self-shadows alone: the floor's are analytic) at its
    // smallest, 64 texels instead of 512.
    ExpectCaught("shadow map 64", RenderVariant("shadow_map_64", "--shadow-map 64"));
    // Antialiasing off.
    if (std::string(c.flags).find("--aa none") == std::string::npos)
        ExpectCaught("aa none", RenderVariant("aa_none", "--aa none"));
}

INSTANTIATE_TEST_SUITE_P(Demo, Perturbed, ::testing::ValuesIn(kGoldenCases), CaseName);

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
    // The scene's settings as flags, with `sky`, `azimuth` and `speed` as given, into `file`.
    auto with_flags = [&](const char* sky, const char* azimuth, const char* speed,
                          const std::string& file) {
        return RunCli("render " + Demo("throw") +
                      " --width 160 --height 90 --frame 60 --camera orbit --distance 3.2 --sky " +
                      sky + " --azimuth " + azimuth + " --speed " + speed + " -o '" + dir + "/" +
                      file + "'");
    };
    ASSERT_EQ(with_flags("dusk", "70", "0.5", "from_flags.png"), 0);
    EXPECT_EQ(Slurp(dir + "/from_file.png"), Slurp(dir + "/from_flags.png"));
    // Flags override an enum, a number and the warp, each to a value the file does not have.
    ASSERT_EQ(
        RunCli("render '" + dir + "/scene.toml' --sky studio --azimuth 100 --speed 0.25 -o '" +
               dir + "/overridden.png'"),
        0);
    EXPECT_NE(Slurp(dir + "/overridden.png"), Slurp(dir + "/from_file.png"));
    ASSERT_EQ(with_flags("studio", "100", "0.25", "overrides_as_flags.png"), 0);
    EXPECT_EQ(Slurp(dir + "/overridden.png"), Slurp(dir + "/overrides_as_flags.png"));
    // Each override on its own changes the frame (so none of them is ignored above).
    for (const char* flag : {"--sky studio", "--azimuth 100", "--speed 0.25"}) {
        ASSERT_EQ(RunCli("render '" + dir + "/scene.toml' " + flag + " -o '" + dir + "/one.png'"),
                  0);
        EXPECT_NE(Slurp(dir + "/one.png"), Slurp(dir + "/from_file.png")) << flag;
    }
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
    expected += "/typo.toml:5:1: unknown key 'azimuht' in [camera] (did you mean 'azimuth'?)\n";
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
