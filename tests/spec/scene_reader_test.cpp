// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ReadSceneText on hostile scene files (issue #7): every refusal is located, and nothing a file
// says can overflow an integer, slip a NaN through or exhaust the stack.
#include "spec/scene_reader.h"

#include <gtest/gtest.h>

#include <string>

namespace mocap::spec {
namespace {

constexpr const char* kActor = "[actor]\nskeleton = \"a.asf\"\nmotion = \"a.amc\"\n";

std::string ErrorOf(const std::string& text) {
    RenderSpec spec;
    std::vector<Origin> given;
    auto ok = ReadSceneText(text, "s.toml", &spec, &given);
    if (ok) ok = CheckGiven(spec, given);
    return ok ? std::string("(parsed)") : ok.error().ToString();
}

TEST(SceneText, ParsesTheExampleKeys) {
    RenderSpec spec;
    std::vector<Origin> given;
    auto ok = ReadSceneText(std::string(kActor) +
                                "[output]\nwidth = 640.0\nframe = 3\n[camera]\neye = [1, 2.5, "
                                "3]\n[warp]\nsteps = [{ speed = 0.25 }]\n",
                            "dir/s.toml", &spec, &given);
    ASSERT_TRUE(ok) << ok.error().ToString();
    ASSERT_EQ(spec.actors.size(), 1u);
    EXPECT_EQ(spec.actors[0].skeleton_path, "dir/a.asf");
    EXPECT_EQ(spec.output.width, 640);
    EXPECT_EQ(spec.output.still, 3);
    ASSERT_TRUE(spec.camera.eye.has_value());
    EXPECT_EQ(spec.camera.eye->y(), 2.5);
    ASSERT_EQ(spec.actors[0].warp.steps.size(), 1u);
    EXPECT_EQ(spec.actors[0].warp.steps[0].speed, 0.25);
    // Every value read is recorded with where it came from.
    EXPECT_EQ(given.size(), 6u);
}

TEST(SceneText, WarpStepsApplyInFileOrderActorFirst) {
    RenderSpec spec;
    std::vector<Origin> given;
    auto ok = ReadSceneText(
        "[actor]\nskeleton = \"a.asf\"\nmotion = \"a.amc\"\nwarp = [{ reverse = true }]\n"
        "[warp]\nsteps = [{ speed = 0.5 }, { resample = 600 }]\n",
        "s.toml", &spec, &given);
    ASSERT_TRUE(ok) << ok.error().ToString();
    const auto& steps = spec.actors[0].warp.steps;
    ASSERT_EQ(steps.size(), 3u);
    EXPECT_EQ(steps[0].kind, anim::WarpStep::Kind::kReverse);
    EXPECT_EQ(steps[1].kind, anim::WarpStep::Kind::kSpeed);
    EXPECT_EQ(steps[2].kind, anim::WarpStep::Kind::kResample);
}

TEST(SceneText, IntegersThatOverflowAreLocatedErrors) {
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nframe = 99999999999\n"),
              "s.toml:5:9: [output] frame is 99999999999 (expected an integer from 0 to "
              "10368000)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nframe = -2\n"),
              "s.toml:5:9: [output] frame is -2 (expected an integer from 0 to 10368000)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nwidth = 9999999999999\n"),
              "s.toml:5:9: [output] width is 9999999999999 (expected an integer from 16 to "
              "8192)");
}

TEST(SceneText, AHugeFloatWhereAnIntegerGoesIsTheWrongType) {
    // toml++'s own float -> int64 conversion is undefined behaviour here (found by scene_fuzz).
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nframe = 9.9e92\n"),
              "s.toml:5:9: [output] frame has the wrong type (expected an integer)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[warp]\nsteps = [{ resample = 1e300 }]\n"),
              "s.toml:5:23: [warp] resample '1e+300' is not a frame count");
}

TEST(SceneText, RangesAndNonFiniteNumbers) {
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nwidth = 100000\n"),
              "s.toml:5:9: [output] width is 100000 (expected an integer from 16 to 8192)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nshadow_map = 0\n"),
              "s.toml:5:14: [output] shadow_map is 0 (expected an integer from 64 to 8192)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[camera]\nfov = nan\n"),
              "s.toml:5:7: [camera] fov is nan (expected a number from 5 to 120)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[camera]\neye = [0, inf, 1]\n"),
              "s.toml:5:7: [camera] eye is [0, inf, 1] (expected 3 numbers from -1000000 to "
              "1000000)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[warp]\nsteps = [{ speed = nan }]\n"),
              "s.toml:5:20: [warp] speed 'nan' is not a number");
}

TEST(SceneText, DeepNestingIsRefusedBeforeTomlParses) {
    // toml++ recursed once per level: [a.a.a...] 100 000 deep overflowed the stack.
    std::string deep = "[";
    for (int i = 0; i < 100000; ++i) deep += "a.";
    deep += "a]\n";
    EXPECT_EQ(ErrorOf(deep),
              "s.toml:1:1025: keys, tables and arrays nested more than 512 deep (expected a "
              "scene such as [warp] steps = [{ speed = 0.5 }])");
    // Dots in strings, comments and numbers do not count.
    std::string dots(5000, '.');
    EXPECT_EQ(ErrorOf(std::string(kActor) + "# " + dots + "\n[sky]\nimage = \"" + dots +
                      "\"\nlighting = 'dusk'\n[camera]\neye = [1.5, 2.5, 3.5]\n"),
              "(parsed)");
}

}  // namespace
}  // namespace mocap::spec
