// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The option table and its two front ends: the same wrong value is an input error at the
// value's FILE:LINE:COL in a scene file and a usage error naming the flag on the command line,
// for every group of settings; and the table itself is consistent.
#include "spec/settings_table.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <set>
#include <string>
#include <vector>

#include "spec/flag_reader.h"
#include "spec/scene_reader.h"
#include "spec/settings_reference.h"

namespace mocap::spec {
namespace {

constexpr const char* kActor = "[actor]\nskeleton = \"a.asf\"\nmotion = \"a.amc\"\n";

// The scene's error (kind, text), or "(ok)".
std::pair<core::ErrorKind, std::string> SceneError(const std::string& tables) {
    RenderSpec spec;
    std::vector<Origin> given;
    auto ok = ReadSceneText(std::string(kActor) + tables, "s.toml", &spec, &given);
    if (ok) ok = CheckGiven(spec, given);
    if (ok) return {core::ErrorKind::kInternal, "(ok)"};
    return {ok.error().kind(), ok.error().ToString()};
}

// `render a.asf a.amc ARGS...` through the flag reader: the error (kind, text), or "(ok)".
std::pair<core::ErrorKind, std::string> FlagError(std::vector<std::string> args,
                                                  RenderSpec* out = nullptr) {
    CLI::App app;
    FlagReader flags(&app, kRenderCommand);
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    app.parse(reversed);
    RenderSpec spec;
    std::vector<Origin> given;
    auto ok = flags.Apply({&spec, &spec.actors.front()}, &given);
    if (ok) ok = CheckGiven(spec, given);
    if (out) *out = spec;
    if (ok) return {core::ErrorKind::kInternal, "(ok)"};
    return {ok.error().kind(), ok.error().ToString()};
}

struct Case {
    const char* group;
    const char* scene;     // the tables after [actor]; the bad value on line 5
    const char* scene_at;  // its expected "s.toml:5:COL: ..." prefix and text
    std::vector<std::string> flags;
    const char* flag_text;  // the expected usage error
};

TEST(Settings, AWrongValueIsLocatedInScenesAndNamedOnFlags) {
    const std::vector<Case> cases = {
        {"warp",
         "[warp]\nsteps = [{ speed = 0 }]\n",
         "s.toml:5:20: [warp] speed 0 is outside",
         {"--speed", "0"},
         "--speed: speed 0 is outside"},
        {"warp",
         "[warp]\noutside = \"wrap\"\n",
         "s.toml:5:11: [warp] outside is \"wrap\" (expected one of clamp, loop)",
         {"--outside", "wrap"},
         "--outside is \"wrap\" (expected one of clamp, loop)"},
        {"video",
         "[output]\ncrf = 70\n",
         "s.toml:5:7: [output] crf is 70 (expected an integer from 0 to 63)",
         {"--crf", "70"},
         "--crf is 70 (expected an integer from 0 to 63)"},
        {"video",
         "[output]\npath = \"o.mp4\"\ncrf = 55\n",
         "s.toml:6:7: [output] crf 55 is outside 0..51",
         {"-o", "o.mp4", "--crf", "55"},
         "--crf: crf 55 is outside 0..51"},
        {"video",
         "[output]\npreset = \"ludicrous\"\n",
         "s.toml:5:10: [output] preset ludicrous",
         {"--preset", "ludicrous"},
         "--preset: preset ludicrous"},
        {"camera",
         "[camera]\nfov = 200\n",
         "s.toml:5:7: [camera] fov is 200 (expected a number from 5 to 120)",
         {"--fov", "200"},
         "--fov is 200 (expected a number from 5 to 120)"},
        {"camera",
         "[camera]\nrig = \"drone\"\n",
         "s.toml:5:7: [camera] rig is \"drone\"",
         {"--camera", "drone"},
         "--camera is \"drone\""},
        {"sky",
         "[sky]\nlighting = \"noon\"\n",
         "s.toml:5:12: [sky] lighting is \"noon\" (expected one of day, dusk, studio)",
         {"--sky-lighting", "noon"},
         "--sky-lighting is \"noon\" (expected one of day, dusk, studio)"},
        {"gl",
         "[gl]\nbackend = \"vulkan\"\n",
         "s.toml:5:11: [gl] backend is \"vulkan\" (expected one of osmesa, egl, auto)",
         {"--gl", "vulkan"},
         "--gl is \"vulkan\" (expected one of osmesa, egl, auto)"},
        {"floor",
         "[floor]\nchecker_colors = [\"#fff\", \"#000000\"]\n",
         "s.toml:5:18: [floor] checker_colors: colour '#fff' is not #rrggbb",
         {"--checker-colors", "#fff,#000000"},
         "--checker-colors: colour '#fff' is not #rrggbb"},
    };
    for (const Case& c : cases) {
        if (std::string(c.scene_at).empty()) continue;
        SCOPED_TRACE(c.scene);
        const auto [scene_kind, scene_text] = SceneError(c.scene);
        EXPECT_EQ(scene_kind, core::ErrorKind::kInput) << c.group;
        EXPECT_EQ(scene_text.rfind(c.scene_at, 0), 0u) << scene_text;
        const auto [flag_kind, flag_text] = FlagError(c.flags);
        EXPECT_EQ(flag_kind, core::ErrorKind::kUsage) << c.group;
        EXPECT_EQ(flag_text.rfind(c.flag_text, 0), 0u) << flag_text;
    }
}

TEST(Settings, BallSettingsAreTheActorsInScenesAndTheFirstActorsOnFlags) {
    // The ball lives in [actor] tables; its flags set the first actor.
    auto [kind, text] = SceneError("bounce = 1.5\n");  // still in [actor]
    EXPECT_EQ(kind, core::ErrorKind::kInput);
    EXPECT_EQ(text, "s.toml:4:10: [actor] bounce is 1.5 (expected a number from 0 to 0.99)");
    auto [flag_kind, flag_text] = FlagError({"--bounce", "1.5"});
    EXPECT_EQ(flag_kind, core::ErrorKind::kUsage);
    EXPECT_EQ(flag_text, "--bounce is 1.5 (expected a number from 0 to 0.99)");
    auto [release_kind, release_text] = FlagError({"--release", "soon"});
    EXPECT_EQ(release_kind, core::ErrorKind::kUsage);
    EXPECT_EQ(release_text.rfind("--release: release 'soon' is not a time", 0), 0u) << release_text;
    RenderSpec spec;
    EXPECT_EQ(FlagError({"--release", "252f", "--no-ball"}, &spec).second, "(ok)");
    EXPECT_FALSE(spec.actors[0].ball.enabled);
    EXPECT_EQ(spec.actors[0].ball.release.kind, ReleaseSpec::Kind::kAt);
    EXPECT_TRUE(spec.actors[0].ball.release.at.in_frames);
}

TEST(Settings, FlagsKeepTheirOrderForWarpStepsAndTheLastValueOtherwise) {
    RenderSpec spec;
    ASSERT_EQ(FlagError({"--speed", "0.5", "--width", "320", "--reverse", "--loop", "0:1x3",
                         "--width", "640", "--eye", "1,2,3"},
                        &spec)
                  .second,
              "(ok)");
    const auto& steps = spec.actors[0].warp.steps;
    ASSERT_EQ(steps.size(), 3u);
    EXPECT_EQ(steps[0].kind, anim::WarpStep::Kind::kSpeed);
    EXPECT_EQ(steps[1].kind, anim::WarpStep::Kind::kReverse);
    EXPECT_EQ(steps[2].kind, anim::WarpStep::Kind::kLoop);
    EXPECT_EQ(steps[2].cycles, 3);
    EXPECT_EQ(spec.output.width, 640);
    EXPECT_EQ(*spec.camera.eye, math::Vec3(1, 2, 3));
    // An azimuth given turns the fit rig's automatic side view off.
    EXPECT_EQ(FlagError({"--azimuth", "10"}, &spec).second, "(ok)");
    EXPECT_FALSE(spec.camera.auto_azimuth);
}

TEST(Settings, TheCheckerColoursReachTheSpecFromBothFrontEnds) {
    RenderSpec from_flags;
    ASSERT_EQ(FlagError({"--checker-colors", "#ffffff,#000000"}, &from_flags).second, "(ok)");
    EXPECT_FLOAT_EQ(from_flags.floor.color_a.x(), 1.0f);
    EXPECT_FLOAT_EQ(from_flags.floor.color_b.z(), 0.0f);
    RenderSpec from_scene;
    std::vector<Origin> given;
    ASSERT_TRUE(ReadSceneText(
        std::string(kActor) + "[floor]\nchecker_colors = [\"#ffffff\", \"#000000\"]\n", "s.toml",
        &from_scene, &given));
    EXPECT_EQ(from_scene.floor.color_a, from_flags.floor.color_a);
    EXPECT_EQ(from_scene.floor.color_b, from_flags.floor.color_b);
}

TEST(Settings, ABlamedValueIsLocatedAtItsLastSourceForItsActor) {
    RenderSpec spec;
    std::vector<Origin> given;
    ASSERT_TRUE(ReadSceneText(
        "[[actor]]\nskeleton = \"a.asf\"\nmotion = \"a.amc\"\nwarp = [{ speed = 0.5 }]\n"
        "[[actor]]\nskeleton = \"b.asf\"\nmotion = \"b.amc\"\n"
        "warp = [{ reverse = true }, { loop = \"0:9\" }]\nrelease = 9\n",
        "s.toml", &spec, &given));
    const core::Error outside(core::ErrorKind::kUsage, "loop 0:9 is outside the clip");
    EXPECT_EQ(LocateBlame(outside, Blame{"", 1, 1}, given).ToString(),
              "s.toml:8:38: [actor 2] loop 0:9 is outside the clip");
    EXPECT_EQ(LocateBlame(outside, Blame{"", 1, 1}, given).kind(), core::ErrorKind::kInput);
    const core::Error late(core::ErrorKind::kUsage, "release at 9 s is outside the clip");
    EXPECT_EQ(LocateBlame(late, Blame{"release", 1}, given).ToString(),
              "s.toml:9:11: [actor 2] release at 9 s is outside the clip");
    // Not given (a default) or another actor's: left as it was.
    EXPECT_EQ(LocateBlame(late, Blame{"release", 0}, given).ToString(), late.ToString());
    EXPECT_EQ(LocateBlame(outside, Blame{"", 0, 3}, given).ToString(), outside.ToString());
}

TEST(Settings, TheTableIsConsistent) {
    std::set<std::string> places, flags;
    for (const Setting& s : Table()) {
        SCOPED_TRACE(fmt::format("[{}] {} {}", s.section, s.key, s.flags));
        EXPECT_FALSE(s.help.empty());
        EXPECT_TRUE(s.apply);
        EXPECT_FALSE(s.key.empty() && s.flags.empty());
        if (!s.key.empty()) {
            EXPECT_TRUE(places.insert(fmt::format("{}.{}", s.section, s.key)).second);
        }
        if (!s.flags.empty()) {
            EXPECT_FALSE(s.LongFlag().empty());
            EXPECT_TRUE(flags.insert(std::string(s.LongFlag())).second);
        }
        if (s.type == ValueType::kInt || s.type == ValueType::kReal) {
            EXPECT_LT(s.lo, s.hi);
        }
        if (s.type == ValueType::kEnum) {
            EXPECT_GE(s.names.size(), 2u);
        }
    }
    // The reference lists every setting.
    const std::string reference = SettingsReference();
    for (const Setting& s : Table()) {
        SCOPED_TRACE(s.flags);
        if (!s.key.empty()) {
            EXPECT_NE(reference.find(fmt::format("`{}`", s.key)), std::string::npos);
        }
        if (!s.flags.empty()) {
            EXPECT_NE(reference.find(fmt::format("`{}`", s.LongFlag())), std::string::npos);
        }
    }
}

}  // namespace
}  // namespace mocap::spec
