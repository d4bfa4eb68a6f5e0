// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ParseSceneText on hostile scene files (issue #7): every refusal is located, and nothing a file
// says can overflow an integer, slip a NaN through or exhaust the stack.
#include "app/scene_file.h"

#include <gtest/gtest.h>

#include <string>

namespace mocap::app {
namespace {

constexpr const char* kActor = "[actor]\nskeleton = \"a.asf\"\nmotion = \"a.amc\"\n";

std::string ErrorOf(const std::string& text) {
    RenderCommandOptions options;
    auto ok = ParseSceneText(
        text, "s.toml", [](const char*) { return false; }, &options);
    return ok ? std::string("(parsed)") : ok.error().ToString();
}

TEST(SceneText, ParsesTheExampleKeys) {
    RenderCommandOptions o;
    auto ok = ParseSceneText(
        std::string(kActor) +
            "[output]\nwidth = 640.0\nframe = 3\n[camera]\neye = [1, 2.5, 3]\n[warp]\nsteps = "
            "[{ speed = 0.25 }]\n",
        "dir/s.toml", [](const char*) { return false; }, &o);
    ASSERT_TRUE(ok) << ok.error().ToString();
    EXPECT_EQ(o.asf_path, "dir/a.asf");
    EXPECT_EQ(o.width, 640);
    EXPECT_EQ(o.still, 3);
    ASSERT_EQ(o.warp.steps.size(), 1u);
}

TEST(SceneText, IntegersThatOverflowAreLocatedErrors) {
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nframe = 99999999999\n"),
              "s.toml:5:9: [output] frame is 99999999999 (expected an integer from -2147483648 "
              "to 2147483647)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nframe = -2\n"),
              "s.toml:5:9: [output] frame is -2 (expected an integer from 0 to 10368000)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nwidth = 9999999999999\n"),
              "s.toml:5:9: [output] width is 9999999999999 (expected an integer from -2147483648 "
              "to 2147483647)");
}

TEST(SceneText, AHugeFloatWhereAnIntegerGoesIsTheWrongType) {
    // toml++'s own float -> int64 conversion is undefined behaviour here (found by scene_fuzz).
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nframe = 9.9e92\n"),
              "s.toml:5:9: [output] frame has the wrong type (expected an integer)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[warp]\nsteps = [{ resample = 1e300 }]\n"),
              "s.toml:5:23: warp step resample expects a frame count");
}

TEST(SceneText, RangesAndNonFiniteNumbers) {
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nwidth = 100000\n"),
              "s.toml:5:9: [output] width is 100000 (expected an integer from 16 to 8192)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[output]\nshadow_map = 0\n"),
              "s.toml:5:14: [output] shadow_map is 0 (expected an integer from 64 to 8192)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[camera]\nfov = nan\n"),
              "s.toml:5:7: [camera] fov is nan (expected a number from 5 to 120)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[camera]\neye = [0, inf, 1]\n"),
              "s.toml:5:7: [camera] eye has the wrong type (expected an array of 3 finite "
              "numbers)");
    EXPECT_EQ(ErrorOf(std::string(kActor) + "[warp]\nsteps = [{ speed = nan }]\n"),
              "s.toml:5:20: warp step speed expects a number k with 1e-6 <= |k| <= 1e6 "
              "(negative plays backwards)");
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
                      "\"\nlighting = '''\n" + dots + "'''\n[camera]\neye = [1.5, 2.5, 3.5]\n"),
              "(parsed)");
}

}  // namespace
}  // namespace mocap::app
