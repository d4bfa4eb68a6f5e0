// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// End-to-end runs of the real mocap-render binary: output formats, exit codes, one-line errors
// and safe outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace mocap::app {
namespace {

namespace fs = std::filesystem;

using ::mocap::testing::RunCli;
using ::mocap::testing::RunResult;
using ::mocap::testing::Slurp;

std::vector<std::string> Lines(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

// A tiny skeleton (2 m tall: one unit is 1/0.0254 inch, a metre) and motion written into the
// scratch folder.
void WriteTinyClip(const std::string& dir) {
    std::ofstream(dir + "/tiny.asf")
        << ":units\n length 0.0254\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n"
           ":bonedata\n begin\n  name a\n  direction 0 1 0\n  length 2\n  axis 0 0 0 XYZ\n"
           "  dof rx\n end\n begin\n  name b\n  direction 1 0 0\n  length 1\n  axis 0 0 0 XYZ\n"
           " end\n:hierarchy\n begin\n  root a\n  a b\n end\n";
    std::ofstream(dir + "/tiny.amc") << ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\na 0\n"
                                        "2\nroot 1 0 0 0 0 0\na 90\n3\nroot 2 0 0 0 0 0\na 0\n";
}

TEST(Cli, JointsCsvHasOneRowPerBonePerFrameInFileOrder) {
    const std::string dir = testing::ScratchDir("cli_joints_csv");
    WriteTinyClip(dir);
    const RunResult r = RunCli("joints tiny.asf tiny.amc --scale 1", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto lines = Lines(r.out);
    ASSERT_EQ(lines.size(), 1u + 3 * 3);
    EXPECT_EQ(lines[0], "frame,bone,x,y,z");
    EXPECT_EQ(lines[1], "0,root,0.000000,0.000000,0.000000");
    EXPECT_EQ(lines[2], "0,a,0.000000,2.000000,0.000000");
    EXPECT_EQ(lines[3], "0,b,1.000000,2.000000,0.000000");
    // Frame 1: root moved to x=1; a turned 90 degrees about x, so it points along +z.
    EXPECT_EQ(lines[5], "1,a,1.000000,0.000000,2.000000");
    EXPECT_EQ(lines[6], "1,b,2.000000,0.000000,2.000000");
}

TEST(Cli, JointsFramesRangeIsHalfOpenAndFpsResamples) {
    const std::string dir = testing::ScratchDir("cli_joints_range");
    WriteTinyClip(dir);
    RunResult r = RunCli("joints tiny.asf tiny.amc --scale 1 --frames 1:2", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto lines = Lines(r.out);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[1].substr(0, 7), "1,root,");
    // At 240 fps the 3 source frames (1/60 s) become 5 output frames; frame 1 is halfway between
    // source frames 0 and 1: root at x = 0.5, a at 45 degrees.
    r = RunCli("joints tiny.asf tiny.amc --scale 1 --fps 240", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    lines = Lines(r.out);
    ASSERT_EQ(lines.size(), 1u + 5 * 3);
    EXPECT_EQ(lines[4], "1,root,0.500000,0.000000,0.000000");
    EXPECT_EQ(lines[5], "1,a,0.500000,1.414214,1.414214");
}

// joints --ball: a "ball" row per frame, with the flight the same under a warp (the source
// times of every other frame of 2x slow motion are those of the source frames: rows agree).
TEST(Cli, JointsBallRowFollowsTheFlightInEveryWarp) {
    const std::string dir = testing::ScratchDir("cli_joints_ball");
    std::string clip = "'";  // built by appending (GCC 12 -Wrestrict false positive)
    clip += testing::DataDir();
    clip += "/skeleton.asf' '";
    clip += testing::DataDir();
    clip += "/throw.amc' --ball --release 221f";
    auto ball_rows = [&](const std::string& flags) {
        const RunResult r = RunCli("joints " + clip + " " + flags, dir);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        std::vector<std::string> rows;
        for (const std::string& line : Lines(r.out)) {
            const auto comma = line.find(',');
            if (line.compare(comma, 6, ",ball,") == 0) rows.push_back(line.substr(comma + 6));
        }
        return std::make_pair(rows, r.err);
    };
    const auto [source, source_err] = ball_rows("");
    ASSERT_EQ(source.size(), 540u);  // one per source frame
    EXPECT_NE(source_err.find("ball: released at source frame 221 (1.8417 s)"), std::string::npos)
        << source_err;
    const auto [slow, slow_err] = ball_rows("--speed 0.5");
    ASSERT_EQ(slow.size(), 2 * 540u - 1);
    for (std::size_t f = 0; f < source.size(); ++f) ASSERT_EQ(slow[2 * f], source[f]) << f;
    // A bad release is a usage error naming the flag.
    const RunResult bad = RunCli("joints " + clip + " --release 99s", dir);
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.err.find("--release"), std::string::npos) << bad.err;
}

TEST(Cli, JointsJsonCarriesTheSameData) {
    const std::string dir = testing::ScratchDir("cli_joints_json");
    WriteTinyClip(dir);
    const RunResult r = RunCli("joints tiny.asf tiny.amc --scale 1 --format json -o out.json", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string json = Slurp(dir + "/out.json");
    EXPECT_NE(json.find("\"bones\": [\"root\",\"a\",\"b\"]"), std::string::npos) << json;
    EXPECT_NE(json.find("{\"frame\":1,\"time\":0.008333333333333333,\"source_time\":"
                        "0.008333333333333333,\"positions\":"
                        "[[1.0,0.0,0.0],[1.0,0.0,2.0],[2.0,0.0,2.0]]}"),
              std::string::npos)
        << json;
}

TEST(Cli, InfoDescribesSkeletonAndMotion) {
    const std::string dir = testing::ScratchDir("cli_info");
    WriteTinyClip(dir);
    const RunResult r = RunCli("info tiny.asf tiny.amc", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("scale     1 m per file unit (0.0254 / 0.0254, from :units)"),
              std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("bones     3 (root + 2), 7 dofs"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("height    2.000 m standing"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("frames    3"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("duration  0.0167 s at 120 fps"), std::string::npos) << r.out;
}

TEST(Cli, BadInputIsOneLocatedLineAndExitCode3) {
    const std::string dir = testing::ScratchDir("cli_bad_input");
    WriteTinyClip(dir);
    std::ofstream(dir + "/bad.amc") << "1\nroot 0 0 0 0 0 0\na 0 zero\n";
    const RunResult r = RunCli("joints tiny.asf bad.amc -o out.csv", dir);
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_EQ(r.err,
              "error: bad.amc:3:5: bone 'a' has more than 1 values (rx); unexpected "
              "'zero' (expected end of line)\n");
    EXPECT_FALSE(fs::exists(dir + "/out.csv"));
    const RunResult missing = RunCli("info nope.asf", dir);
    EXPECT_EQ(missing.exit_code, 3);
    EXPECT_EQ(missing.err.rfind("error: nope.asf: cannot open", 0), 0u) << missing.err;
}

TEST(Cli, BadFlagsExitWithCode2) {
    const std::string dir = testing::ScratchDir("cli_bad_flags");
    WriteTinyClip(dir);
    for (const char* args :
         {"joints tiny.asf tiny.amc --bogus", "joints tiny.asf tiny.amc --scale -1",
          "joints tiny.asf tiny.amc --frames 5:2", "joints tiny.asf tiny.amc --frames 0:4",
          "joints tiny.asf tiny.amc --format xml", "joints tiny.asf", "", "frobnicate"}) {
        const RunResult r = RunCli(args, dir);
        EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << args << ": " << r.err;
        EXPECT_EQ(Lines(r.err).size(), 1u) << args << ": " << r.err;
    }
}

TEST(Cli, OutputIsAtomicAndNeverOverwritesAnInput) {
    const std::string dir = testing::ScratchDir("cli_output");
    WriteTinyClip(dir);
    const std::string amc_before = Slurp(dir + "/tiny.amc");
    RunResult r = RunCli("joints tiny.asf tiny.amc -o tiny.amc", dir);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find("same file as the input"), std::string::npos) << r.err;
    EXPECT_EQ(Slurp(dir + "/tiny.amc"), amc_before);
    // A failed run keeps a previous good output.
    std::ofstream(dir + "/out.csv") << "previous\n";
    r = RunCli("joints tiny.asf tiny.amc -o out.csv --frames 0:9", dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(Slurp(dir + "/out.csv"), "previous\n");
    r = RunCli("joints tiny.asf tiny.amc -o no/such/dir/out.csv", dir);
    EXPECT_EQ(r.exit_code, 4);
    // Nothing but the inputs and the kept output are left: no temporary files.
    int entries = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 3);
}

// The demo clips' joints from mocap-render equal those of the independent FK in
// data/generator/generate.py (which reads the written files back). Directions there are used as
// written (unit to about 1e-6); here they are normalised, hence the 2e-6 m tolerance.
TEST(Cli, DemoJointsMatchTheGeneratorsIndependentFk) {
#ifndef MOCAP_PYTHON
    GTEST_SKIP() << "python3 not found at configure time";
#else
    const std::string dir = testing::ScratchDir("cli_generator_fk");
    const std::string data = testing::DataDir();
    for (const char* clip : {"run", "throw"}) {
        const std::string frames = "0,100,221,400";
        const std::string py = std::string("'") + MOCAP_PYTHON + "' '" + data +
                               "/generator/generate.py' --joints " + frames + " --clip " + clip +
                               " > '" + dir + "/expected.csv'";
        ASSERT_EQ(std::system(py.c_str()), 0) << py;
        const auto expected = Lines(Slurp(dir + "/expected.csv"));
        const RunResult r = RunCli(
            "joints '" + data + "/skeleton.asf' '" + data + "/" + clip + ".amc' --precision 9",
            dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        std::map<std::string, std::array<double, 3> > ours;
        for (const std::string& line : Lines(r.out)) {
            const auto c1 = line.find(',');
            const auto c2 = line.find(',', c1 + 1);
            if (c1 == std::string::npos || line[0] == 'f') continue;
            std::array<double, 3> p{};
            std::sscanf(line.c_str() + c2 + 1, "%lf,%lf,%lf", &p[0], &p[1], &p[2]);
            ours[line.substr(0, c2)] = p;
        }
        ASSERT_GT(expected.size(), 4u * 31);
        int compared = 0;
        for (std::size_t i = 1; i < expected.size(); ++i) {
            const std::string& line = expected[i];
            const auto c2 = line.find(',', line.find(',') + 1);
            std::array<double, 3> p{};
            std::sscanf(line.c_str() + c2 + 1, "%lf,%lf,%lf", &p[0], &p[1], &p[2]);
            const auto it = ours.find(line.substr(0, c2));
            ASSERT_NE(it, ours.end()) << line;
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(it->second[k], p[k], 2e-6) << clip << " " << line;
            ++compared;
        }
        EXPECT_EQ(compared, 4 * 31) << clip;
    }
#endif
}

TEST(Cli, WarpWritesAnAmcThatReadsBack) {
    const std::string dir = testing::ScratchDir("cli_warp");
    WriteTinyClip(dir);
    RunResult r = RunCli("warp tiny.asf tiny.amc --resample 5 -o slow.amc", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "wrote slow.amc: 5 frames, 0.0333 s at 120 fps (warp: resample 5)\n");
    const std::string amc = Slurp(dir + "/slow.amc");
    // A comment saying what was done, then the input's header keywords.
    EXPECT_EQ(amc.rfind("# warped by mocap-render: resample 5; 5 frames for 120 fps (source 3 "
                        "frames at 120 fps)\n:FULLY-SPECIFIED\n:DEGREES\n1\n",
                        0),
              0u)
        << amc;
    // Frame 2 of 5 is halfway between source frames 1 and 2: root x 0.5 file units, a at 45 deg.
    EXPECT_NE(amc.find("\n2\nroot 0.5 0 0 0 0 0\na 45\n3\n"), std::string::npos) << amc;
    // The joints of the written file equal the joints of the warp applied on the fly.
    r = RunCli("joints tiny.asf slow.amc --scale 1", dir);
    const RunResult direct = RunCli("joints tiny.asf tiny.amc --scale 1 --resample 5", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_EQ(direct.exit_code, 0) << direct.err;
    EXPECT_EQ(Lines(r.out).size(), 1u + 5 * 3);
    EXPECT_EQ(r.out, direct.out);
}

TEST(Cli, WarpFlagsApplyInCommandLineOrder) {
    const std::string dir = testing::ScratchDir("cli_warp_order");
    WriteTinyClip(dir);
    // Reverse then speed 0.5 (8 output frames from the end), against speed then reverse: the
    // same frames here because both cover the whole clip; the order matters with ranges.
    RunResult a = RunCli("joints tiny.asf tiny.amc --scale 1 --speed 0.5 --reverse", dir);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(Lines(a.out).size(), 1u + 5 * 3);
    EXPECT_EQ(Lines(a.out)[1], "0,root,2.000000,0.000000,0.000000");
    // --loop over source frames 0:1 twice: x goes 0, 0.5, 0 (second cycle), 0.5, 1.
    RunResult b = RunCli("joints tiny.asf tiny.amc --scale 1 --fps 240 --loop 0f:1fx2", dir);
    ASSERT_EQ(b.exit_code, 0) << b.err;
    std::vector<std::string> roots;
    for (const std::string& line : Lines(b.out)) {
        if (line.find(",root,") != std::string::npos)
            roots.push_back(line.substr(line.find(",root,") + 6, 8));
    }
    EXPECT_EQ(roots, (std::vector<std::string>{"0.000000", "0.500000", "0.000000", "0.500000",
                                               "1.000000"}));
}

TEST(Cli, BadWarpSpecsAreUsageErrors) {
    const std::string dir = testing::ScratchDir("cli_bad_warps");
    WriteTinyClip(dir);
    const std::pair<const char*, const char*> cases[] = {
        {"--resample 0", "--resample: resample to 0 frames is invalid"},
        {"--resample 1", "at least 2 frames"},
        {"--resample x", "not a frame count"},
        {"--speed 0", "--speed: speed 0 is outside 1e-6..1e6"},
        {"--speed fast", "not a number"},
        {"--keys 0:0,1:0.001,0.5:0", "strictly increasing"},
        {"--keys '0:0;1:1'", "is not a time"},
        {"--keys 0:0", "at least 2 keys"},
        {"--keys 0:0,1:5", "outside the clip"},
        {"--loop 1f:9f", "outside the clip or empty"},
        {"--pingpong 2f:1f", "--pingpong: pingpong 2f:1f is empty"},
        {"--loop 0:1fx0", "bad repeat count"},
        {"--fps 0", "--fps"},
    };
    for (const auto& [flags, fragment] : cases) {
        const RunResult r = RunCli(std::string("warp tiny.asf tiny.amc -o out.amc ") + flags, dir);
        EXPECT_EQ(r.exit_code, 2) << flags << ": " << r.err;
        EXPECT_NE(r.err.find(fragment), std::string::npos) << flags << ": " << r.err;
        EXPECT_EQ(Lines(r.err).size(), 1u) << r.err;
        EXPECT_FALSE(fs::exists(dir + "/out.amc")) << flags;
    }
    const RunResult same = RunCli("warp tiny.asf tiny.amc -o tiny.amc --speed 2", dir);
    EXPECT_EQ(same.exit_code, 4) << same.err;
}

}  // namespace
}  // namespace mocap::app
