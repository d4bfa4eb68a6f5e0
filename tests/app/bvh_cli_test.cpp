// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Motion files from outside the CMU set, through the binary: BVH in every command that reads a
// clip, ASF unit words, the height warning and --body-height.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>

#include "test_support.h"

namespace mocap::app {
namespace {

using ::mocap::testing::RunCli;
using ::mocap::testing::RunResult;

// A 1.75 m figure in centimetres, Y up, standing with its feet 80 cm below y = 0 (as exported
// from a tool whose origin is at the hips), with Mixamo-style names; 30 fps, 3 frames.
void WriteCentimetreBvh(const std::string& path) {
    std::ofstream(path)
        << "HIERARCHY\nROOT mixamorig:Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition "
           "Zposition Zrotation Xrotation Yrotation\n"
           "\tJOINT mixamorig:Spine\n\t{\n\t\tOFFSET 0 20 0\n\t\tCHANNELS 3 Zrotation Xrotation "
           "Yrotation\n"
           "\t\tJOINT mixamorig:Head\n\t\t{\n\t\t\tOFFSET 0 55 0\n\t\t\tCHANNELS 3 Zrotation "
           "Xrotation Yrotation\n\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 20 0\n\t\t\t}\n\t\t}\n"
           "\t\tJOINT mixamorig:RightArm\n\t\t{\n\t\t\tOFFSET -15 45 0\n\t\t\tCHANNELS 3 "
           "Zrotation Xrotation Yrotation\n"
           "\t\t\tJOINT mixamorig:RightHand\n\t\t\t{\n\t\t\t\tOFFSET -55 0 0\n\t\t\t\tCHANNELS 3 "
           "Zrotation Xrotation Yrotation\n\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET -10 0 0"
           "\n\t\t\t\t}\n\t\t\t}\n\t\t}\n\t}\n"
           "\tJOINT mixamorig:RightUpLeg\n\t{\n\t\tOFFSET -10 0 0\n\t\tCHANNELS 3 Zrotation "
           "Xrotation Yrotation\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -80 0\n\t\t}\n\t}\n"
           "}\nMOTION\nFrames: 3\nFrame Time: 0.0333333\n"
           "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
           "1 0 0 0 0 0 0 0 0 0 0 0 90 0 0 0 0 0 0 0 0\n"
           "2 0 0 0 0 0 0 0 0 0 0 0 90 0 0 30 0 0 0 0 0\n";
}

// The rows of a `joints` CSV: "frame,bone" -> x, y, z.
std::map<std::string, std::array<double, 3>> JointRows(const std::string& csv) {
    std::map<std::string, std::array<double, 3>> rows;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::istringstream row(line);
        std::string frame, bone, x, y, z;
        std::getline(row, frame, ',');
        std::getline(row, bone, ',');
        std::getline(row, x, ',');
        std::getline(row, y, ',');
        std::getline(row, z, ',');
        rows[frame + "," + bone] = {std::stod(x), std::stod(y), std::stod(z)};
    }
    return rows;
}

// The lowest y of any bone end over a `joints` CSV.
double LowestY(const std::string& csv) {
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& [key, p] : JointRows(csv)) lowest = std::min(lowest, p[1]);
    return lowest;
}

TEST(BvhCli, InfoSaysWhatWasReadAndAssumed) {
    const std::string dir = testing::ScratchDir("bvh_cli_info");
    WriteCentimetreBvh(dir + "/fig.bvh");
    const RunResult r = RunCli("info fig.bvh", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    for (const char* line :
         {"  bvh       6 joints, 3 End Sites, Frame Time 0.0333333 s",
          "  up        y (guessed from the rest pose; --up y|z overrides)",
          "  units     cm (guessed: the rest pose is 175 file units tall), angle deg",
          "  scale     0.01 m per file unit (from the guessed unit; --scale or --body-height "
          "overrides)",
          "  floor     moved +0.8000 m so that the lowest joint over the clip is at y = 0",
          "  height    1.750 m standing",
          "  parts     right hand mixamorig:RightHand, left hand -, right foot -, left foot -, "
          "head mixamorig:Head",
          "motion    fig.bvh", "  frames    3",
          "  duration  0.0667 s at 30 fps (source; from the BVH's Frame Time)"}) {
        EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
    }
    const RunResult scaled = RunCli("info fig.bvh --scale 0.02", dir);
    EXPECT_NE(scaled.out.find("  units     set by --scale or --body-height (a guess would be "
                              "cm), angle deg\n"),
              std::string::npos)
        << scaled.out;
    const RunResult fps = RunCli("info fig.bvh --source-fps 60", dir);
    EXPECT_NE(fps.out.find("at 60 fps (source; from --source-fps)"), std::string::npos) << fps.out;
}

TEST(BvhCli, JointsStandOnTheFloorAndTheDefaultBallFindsTheHand) {
    const std::string dir = testing::ScratchDir("bvh_cli_joints");
    WriteCentimetreBvh(dir + "/fig.bvh");
    const RunResult r = RunCli("joints fig.bvh -o -", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NEAR(LowestY(r.out), 0.0, 1e-9);
    // Frame 1 turns the arm down (Zrotation 90 on RightArm): the hand's bone end goes from
    // (-0.80, 1.45, 0) at rest to (-0.15, 0.80, 0), shifted 1 cm in x by the root's Xposition
    // (the clip is lifted 0.8 m onto the floor).
    EXPECT_NE(r.out.find("0,mixamorig:RightHand,-0.800000,1.450000,0.000000"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("1,mixamorig:RightHand,-0.140000,0.800000,0.000000"), std::string::npos)
        << r.out;
    const RunResult ball = RunCli("joints fig.bvh -o - --ball --release never", dir);
    ASSERT_EQ(ball.exit_code, 0) << ball.err;
    EXPECT_NE(ball.out.find(",ball,"), std::string::npos) << ball.out;
}

TEST(BvhCli, RenderTakesABvhAlone) {
    const std::string dir = testing::ScratchDir("bvh_cli_render");
    WriteCentimetreBvh(dir + "/fig.bvh");
    const RunResult r =
        RunCli("render fig.bvh -o still.png --frame 1 --width 64 --height 36 -q", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(dir + "/still.png"));
}

TEST(BvhCli, ConvertWritesBvhToStandardOutputAndTheDefaultBallNeedsNoHand) {
    const std::string dir = testing::ScratchDir("bvh_cli_convert");
    WriteCentimetreBvh(dir + "/fig.bvh");
    const RunResult out = RunCli("convert fig.bvh -o - -q", dir);
    ASSERT_EQ(out.exit_code, 0) << out.err;
    EXPECT_EQ(out.out.rfind("HIERARCHY\nROOT mixamorig:Hips\n", 0), 0u) << out.out;
    // No bone is a right hand: render's default ball is left out, an asked-for one is an error.
    std::ofstream(dir + "/handless.bvh") << [&] {
        std::string text = testing::Slurp(dir + "/fig.bvh");
        text.replace(text.find("mixamorig:RightHand"), 19, "mixamorig:Paw");
        return text;
    }();
    const RunResult render =
        RunCli("render handless.bvh -o still.png --frame 0 --width 64 --height 36 -q", dir);
    EXPECT_EQ(render.exit_code, 0) << render.err;
    const RunResult asked = RunCli("joints handless.bvh --ball -o j.csv -q", dir);
    EXPECT_EQ(asked.exit_code, 2) << asked.err;
}

TEST(BvhCli, ConvertToAmcWritesTheAsfBesideItWithTheSameJoints) {
    const std::string dir = testing::ScratchDir("bvh_cli_to_amc");
    WriteCentimetreBvh(dir + "/fig.bvh");
    const RunResult convert = RunCli("convert fig.bvh -o out.amc", dir);
    ASSERT_EQ(convert.exit_code, 0) << convert.err;
    EXPECT_EQ(convert.err.rfind("wrote out.amc and out.asf: 3 frames", 0), 0u) << convert.err;
    const std::string asf = testing::Slurp(dir + "/out.asf");
    EXPECT_NE(asf.find(":units\n  mass 1\n  length 2.54\n"), std::string::npos) << asf;
    EXPECT_NE(asf.find("name mixamorig:RightHand\n"), std::string::npos) << asf;
    EXPECT_EQ(testing::Slurp(dir + "/out.amc").find(":FULLY-SPECIFIED\n:DEGREES\n1\n"),
              testing::Slurp(dir + "/out.amc").find(":FULLY-SPECIFIED"));
    const RunResult from_bvh = RunCli("joints fig.bvh -o -", dir);
    const RunResult from_amc = RunCli("joints out.asf out.amc -o -", dir);
    ASSERT_EQ(from_bvh.exit_code, 0) << from_bvh.err;
    ASSERT_EQ(from_amc.exit_code, 0) << from_amc.err;
    const auto a = JointRows(from_bvh.out), b = JointRows(from_amc.out);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 20u);
    for (const auto& [key, p] : a) {
        ASSERT_EQ(b.count(key), 1u) << key;
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(b.at(key)[i], p[i], 2e-6) << key;
    }
}

TEST(BvhCli, ConvertToAmcCommitsBothFilesOrNeither) {
    const std::string dir = testing::ScratchDir("bvh_cli_pair");
    // A clip long enough that its AMC outgrows a 64 KiB file limit while its ASF does not.
    std::string text =
        "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition "
        "Zposition Zrotation Xrotation Yrotation\n JOINT Head\n {\n  OFFSET 0 "
        "60 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n"
        "   OFFSET 0 20 0\n  }\n }\n}\nMOTION\nFrames: 3000\nFrame Time: "
        "0.0333333\n";
    for (int f = 0; f < 3000; ++f)
        text += "0 90 " + std::to_string(f) + " 1.5 2.5 3.5 4.5 5.5 6.5\n";
    std::ofstream(dir + "/long.bvh") << text;
    std::ofstream(dir + "/big.asf") << "precious skeleton\n";
    std::ofstream(dir + "/big.amc") << "precious motion\n";
    const RunResult full = RunCli("convert long.bvh -o big.amc", dir, "ulimit -f 64;");
    EXPECT_EQ(full.exit_code, 4) << full.err;
    EXPECT_NE(full.err.find("big.amc: write failed: File too large"), std::string::npos)
        << full.err;
    EXPECT_EQ(testing::Slurp(dir + "/big.asf"), "precious skeleton\n");
    EXPECT_EQ(testing::Slurp(dir + "/big.amc"), "precious motion\n");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
    // Written whole, the pair says what an AMC cannot hold: its rate.
    const RunResult ok = RunCli("convert long.bvh -o big.amc", dir);
    ASSERT_EQ(ok.exit_code, 0) << ok.err;
    EXPECT_NE(ok.err.find("warning: an AMC stores no frame rate and its readers assume 120 fps; "
                          "read this one with --source-fps 30\n"),
              std::string::npos)
        << ok.err;
    EXPECT_NE(testing::Slurp(dir + "/big.asf").find(":bonedata"), std::string::npos);
    // A motion is never written over a skeleton's name.
    const RunResult asf = RunCli("convert long.bvh -o big.asf", dir);
    EXPECT_EQ(asf.exit_code, 2) << asf.err;
    EXPECT_EQ(asf.err,
              "error: -o big.asf names a skeleton file; a motion goes to OUT.amc or OUT.bvh (a "
              "BVH written as OUT.amc gets OUT.asf beside it)\n");
}

TEST(BvhCli, MisuseIsAUsageError) {
    const std::string dir = testing::ScratchDir("bvh_cli_misuse");
    WriteCentimetreBvh(dir + "/fig.bvh");
    const RunResult two = RunCli("info fig.bvh other.amc", dir);
    EXPECT_EQ(two.exit_code, 2);
    EXPECT_EQ(two.err,
              "error: fig.bvh is a BVH, which holds its own motion (expected no motion file "
              "after it, found other.amc)\n");
    const RunResult as_motion = RunCli("joints other.asf fig.bvh -o j.csv", dir);
    EXPECT_EQ(as_motion.exit_code, 2);
    EXPECT_EQ(as_motion.err,
              "error: fig.bvh is a BVH, which holds its own skeleton (expected it alone, without "
              "other.asf)\n");
    // As AMC a BVH needs a file beside which its ASF goes.
    const RunResult warp = RunCli("warp fig.bvh -o -", dir);
    EXPECT_EQ(warp.exit_code, 2);
    EXPECT_EQ(warp.err,
              "error: fig.bvh is a BVH: as AMC it is written with its skeleton beside it "
              "(expected -o OUT.amc, which also writes OUT.asf; found -o -)\n");
    const RunResult up = RunCli("info fig.bvh --up x", dir);
    EXPECT_EQ(up.exit_code, 2) << up.err;
}

// A one-bone ASF whose `:units length` is the given text, `length 100` file units tall.
std::string AsfWithLengthUnit(const std::string& unit) {
    return ":units\n mass kg\n length " + unit +
           "\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n:bonedata\n begin\n"
           "  name a\n  direction 0 1 0\n  length 100\n  axis 0 0 0 XYZ\n end\n"
           ":hierarchy\n begin\n  root a\n end\n";
}

TEST(AsfUnits, LengthAndMassWordsAreRead) {
    const std::string dir = testing::ScratchDir("asf_unit_words");
    const struct {
        const char* word;
        const char* scale;
    } cases[] = {{"cm", "0.01 m per file unit"},
                 {"mm", "0.001 m per file unit"},
                 {"m", "1 m per file unit"},
                 {"inch", "0.0254 m per file unit"}};
    for (const auto& c : cases) {
        std::ofstream(dir + "/s.asf") << AsfWithLengthUnit(c.word);
        const RunResult r = RunCli("info s.asf", dir);
        ASSERT_EQ(r.exit_code, 0) << c.word << ": " << r.err;
        EXPECT_NE(r.out.find(c.scale), std::string::npos) << c.word << "\n" << r.out;
    }
    std::ofstream(dir + "/s.asf") << AsfWithLengthUnit("furlong");
    const RunResult bad = RunCli("info s.asf", dir);
    EXPECT_EQ(bad.exit_code, 3);
    EXPECT_EQ(bad.err,
              "error: s.asf:3:9: unknown length unit 'furlong' (expected a number, or m, cm, mm, "
              "in or ft)\n");
}

TEST(AsfUnits, AnImplausibleHeightWarnsOnceAndBodyHeightScalesToIt) {
    const std::string dir = testing::ScratchDir("asf_height");
    std::ofstream(dir + "/s.asf") << AsfWithLengthUnit("m");  // 100 m tall
    const RunResult r = RunCli("info s.asf", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err,
              "warning: s.asf: the skeleton stands 100 m tall (rest pose) at 1 m per file unit, "
              "outside 0.3 to 3 m (check its units): --scale 0.0175 or --body-height 1.75 makes it "
              "1.75 m\n");
    const RunResult fixed = RunCli("info s.asf --body-height 1.75", dir);
    ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
    EXPECT_EQ(fixed.err, "");
    EXPECT_NE(fixed.out.find("height    1.750 m standing"), std::string::npos) << fixed.out;
    EXPECT_NE(fixed.out.find("0.0175 m per file unit (from --scale or --body-height)"),
              std::string::npos)
        << fixed.out;
    EXPECT_EQ(RunCli("info s.asf --scale 0.0175", dir).err, "");
    EXPECT_EQ(RunCli("info s.asf -q", dir).err, "");
    const RunResult both = RunCli("info s.asf --scale 0.0175 --body-height 1.8", dir);
    EXPECT_EQ(both.exit_code, 2);
    EXPECT_EQ(both.err,
              "error: --scale 0.0175 and --body-height 1.8 both set the size of s.asf (expected "
              "one of them)\n");
}

}  // namespace
}  // namespace mocap::app
