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
         "s.toml:5:12: [sky] lighting is \"noon\" (expected one of day, dusk, studio, white)",
         {"--sky-lighting", "noon"},
         "--sky-lighting is \"noon\" (expected one of day, dusk, studio, white)"},
        {"gl",
         "[gl]\nbackend = \"vulkan\"\n",
         "s.toml:5:11: [gl] backend is \"vulkan\" (expected one of osmesa, egl, auto)",
         {"--gl", "vulkan"},
         "--gl is \"vulkan\" (expected one of osmesa, egl, auto)"},
        {"look",
         "[look]\ntrail = \"hands:0\"\n",
         "s.toml:5:9: [look] trail 'hands:0': '0' is not a window in seconds",
         {"--trail", "hands:0"},
         "--trail: trail 'hands:0': '0' is not a window in seconds"},
        {"look",
         "[look]\npreset = \"glossy\"\n",
         "s.toml:5:10: [look] preset is \"glossy\" (expected one of clean, studio, report)",
         {"--look", "glossy"},
         "--look is \"glossy\" (expected one of clean, studio, report)"},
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
    // The ball is off unless asked for: by --ball, or by any other ball setting, unless
    // --no-ball says no (in either order).
    EXPECT_FALSE(RenderSpec{}.actors[0].ball.On());
    RenderSpec spec;
    EXPECT_EQ(FlagError({"--release", "252f", "--no-ball"}, &spec).second, "(ok)");
    EXPECT_FALSE(spec.actors[0].ball.On());
    EXPECT_EQ(spec.actors[0].ball.release.kind, ReleaseSpec::Kind::kAt);
    EXPECT_TRUE(spec.actors[0].ball.release.at.in_frames);
    for (const std::vector<std::string>& asks : {std::vector<std::string>{"--ball"},
                                                 {"--release", "2.1"},
                                                 {"--ball-bone", "lhand"},
                                                 {"--ball-radius", "0.2"},
                                                 {"--gravity", "3"},
                                                 {"--bounce", "0.2"},
                                                 {"--ball-offset", "0,0,0"}}) {
        RenderSpec asked;
        EXPECT_EQ(FlagError(asks, &asked).second, "(ok)");
        EXPECT_TRUE(asked.actors[0].ball.On()) << asks[0];
        std::vector<std::string> refused = asks;
        refused.insert(refused.begin(), "--no-ball");
        RenderSpec no;
        EXPECT_EQ(FlagError(refused, &no).second, "(ok)");
        EXPECT_EQ(no.actors[0].ball.On(), asks[0] == "--ball") << asks[0];
    }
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

// ---- Issue #18: numbers at the edges, NULs and control characters, the camera's directions.

namespace mocap::spec {
namespace {

TEST(Settings, EdgeNumbersAreRefusedWhereTheyEnterFromBothFrontEnds) {
    struct Edge {
        const char* scene;  // the tables after [actor]; the bad value on line 5
        const char* scene_text;
        std::vector<std::string> flags;
        const char* flag_text;
    };
    const std::vector<Edge> edges = {
        {"[output]\nfps = nan\n",
         "s.toml:5:7: [output] fps is nan (expected a number from",
         {"--fps", "nan"},
         "--fps is 'nan' (expected a number from 0.001"},
        {"[output]\nfps = -inf\n",
         "s.toml:5:7: [output] fps is -inf",
         {"--fps", "-inf"},
         "--fps is '-inf'"},
        {"[output]\nfps = 1e308\n",
         "s.toml:5:7: [output] fps is 1e+308",
         {"--fps", "1e308"},
         "--fps is 1e+308"},
        {"[output]\nfps = 4.9e-324\n",
         "s.toml:5:7: [output] fps is 5e-324",
         {"--fps", "4.9e-324"},
         "--fps is 5e-324"},
        {"[camera]\neye = [0, 1e308, 3]\n",
         "s.toml:5:7: [camera] eye is [0, 1e+308, 3] (expected 3 "
         "numbers from -1000000 to 1000000)",
         {"--eye", "0,1e308,3"},
         "--eye is [0, 1e+308, 3] (expected 3 numbers from -1000000"},
        {"[camera]\ntarget = [inf, 0, 0]\n",
         "s.toml:5:10: [camera] target is [inf, 0, 0]",
         {"--target", "inf,0,0"},
         "--target is 'inf'"},
        {"[camera]\ndistance = 1e7\n",
         "s.toml:5:12: [camera] distance is 10000000 (expected a "
         "number from 1e-06 to 1000000)",
         {"--distance", "1e7"},
         "--distance is 10000000"},
        {"[camera]\ndistance = -0.0\n",
         "s.toml:5:12: [camera] distance is -0",
         {"--distance", "-0"},
         "--distance is -0"},
        {"[ghost]\noffset = [1e7, 0, 0]\n",
         "s.toml:5:10: [ghost] offset is [10000000, 0, 0]",
         {"--ghost-offset", "1e7,0,0"},
         "--ghost-offset is [10000000, 0, 0]"},
        {"[floor]\ntile = 1e-320\n",
         "s.toml:5:8: [floor] tile is 1e-320",
         {"--floor-tile", "1e-320"},
         "--floor-tile is 1e-320"},
        {"[camera]\nelevation = nan\n",
         "s.toml:5:13: [camera] elevation is nan",
         {"--elevation", "nan"},
         "--elevation is 'nan'"},
    };
    for (const Edge& e : edges) {
        SCOPED_TRACE(e.scene);
        const auto [scene_kind, scene_text] = SceneError(e.scene);
        EXPECT_EQ(scene_kind, core::ErrorKind::kInput);
        EXPECT_EQ(scene_text.rfind(e.scene_text, 0), 0u) << scene_text;
        const auto [flag_kind, flag_text] = FlagError(e.flags);
        EXPECT_EQ(flag_kind, core::ErrorKind::kUsage);
        EXPECT_EQ(flag_text.rfind(e.flag_text, 0), 0u) << flag_text;
    }
    // An actor's offset and the ball's are positions too.
    const std::string actor = "[actor]\nskeleton = \"a.asf\"\nmotion = \"a.amc\"\n";
    for (const char* key : {"offset = [0, 0, 1e308]\n", "ball_offset = [0, 0, 1e308]\n"}) {
        RenderSpec spec;
        std::vector<Origin> given;
        auto ok = ReadSceneText(actor + key, "s.toml", &spec, &given);
        ASSERT_FALSE(ok) << key;
        EXPECT_NE(ok.error().ToString().find("s.toml:4:"), std::string::npos);
        EXPECT_NE(ok.error().ToString().find("is [0, 0, 1e+308]"), std::string::npos);
    }
    // An integer too large for a double's 53 bits is still a number, checked like one (found by
    // settings_fuzz: toml++ gives no double for it, and the reader read an arbitrary one).
    for (const char* big : {"-9223372036854775808", "9223372036854775807", "9007199254740993"}) {
        RenderSpec spec;
        std::vector<Origin> given;
        auto ok = ReadSceneText(actor + "gravity = " + big + "\n", "s.toml", &spec, &given);
        ASSERT_FALSE(ok) << big;
        EXPECT_EQ(ok.error().ToString().rfind("s.toml:4:11: [actor] gravity is ", 0), 0u)
            << ok.error().ToString();
    }
    EXPECT_EQ(SceneError("[camera]\neye = [9007199254740993, 0, 0]\n")
                  .second.rfind("s.toml:5:7: [camera] eye is [9007199254740992, 0, 0]", 0),
              0u);
    // -0 where 0 is in range is 0.
    EXPECT_EQ(SceneError("[actor.ball_offset]\n").second.find("(ok)"), std::string::npos);
    EXPECT_EQ(FlagError({"--gravity", "-0", "--frame", "-0"}).second, "(ok)");
}

TEST(Settings, ALookatEyeOnItsTargetIsAUsageErrorLocatedAtTheEye) {
    const auto [scene_kind, scene_text] =
        SceneError("[camera]\neye = [0, 1, 0]\ntarget = [0, 1, 0]\nrig = \"lookat\"\n");
    EXPECT_EQ(scene_kind, core::ErrorKind::kInput);
    EXPECT_EQ(scene_text.rfind("s.toml:5:7: [camera] eye [0, 1, 0] and target [0, 1, 0] are the "
                               "same point (expected an eye at least 1e-06 m from the target)",
                               0),
              0u)
        << scene_text;
    const auto [flag_kind, flag_text] =
        FlagError({"--camera", "lookat", "--eye", "0,1,0", "--target", "0,1.0000000001,0"});
    EXPECT_EQ(flag_kind, core::ErrorKind::kUsage);
    EXPECT_EQ(flag_text.rfind("--eye: eye [0, 1, 0] and target", 0), 0u) << flag_text;
    // Only lookat uses the eye; apart by a micrometre is apart.
    EXPECT_EQ(FlagError({"--camera", "orbit", "--eye", "0,1,0", "--target", "0,1,0"}).second,
              "(ok)");
    EXPECT_EQ(
        FlagError({"--camera", "lookat", "--eye", "0,1,0", "--target", "0,1.000002,0"}).second,
        "(ok)");
    // With a default (the clip's centre) it is found once the clip is known.
    scene::CameraRig rig;
    rig.kind = scene::CameraRig::Kind::kLookAt;
    rig.eye = math::Vec3(1, 2, 3);
    scene::Bounds box;
    box.min = box.max = math::Vec3(1, 2, 3);
    auto ok = scene::CheckRig(rig, box);
    ASSERT_FALSE(ok);
    EXPECT_NE(ok.error().message().find("(the clip's centre) are the same point"),
              std::string::npos);
}

TEST(Settings, StringsRefuseNulAndPathsControlCharactersAtTheValue) {
    EXPECT_EQ(SceneError("[output]\npath = \"s.toml\\u0000.png\"\n").second,
              "s.toml:5:8: [output] path has a NUL byte (expected text without \\u0000)");
    EXPECT_EQ(SceneError("[floor]\ncheckier = 1\n").second.find("s.toml:5:1:"), 0u);
    EXPECT_EQ(SceneError("[floor]\nchecker_colors = [\"#000000\", \"#ffffff\\u0000\"]\n").second,
              "s.toml:5:18: [floor] checker_colors has a NUL byte (expected text without \\u0000)");
    EXPECT_EQ(SceneError("[output]\npath = \"a\\nb.png\"\n").second,
              "s.toml:5:8: [output] path has the control character \\x0a (expected a file name "
              "without control characters)");
    EXPECT_EQ(SceneError("[sky]\nimage = \"sky\\u001b[2J.png\"\n")
                  .second.find("s.toml:5:9: [sky] image has the control character \\x1b"),
              0u);
    EXPECT_EQ(FlagError({"-o", "a\tb.png"}).second.find("--output has the control character \\x09"),
              0u);
    // A name shown in a message keeps the error on one line.
    const std::string enum_error = SceneError("[output]\naa = \"ms\\naa\\u0000\"\n").second;
    EXPECT_EQ(enum_error.find('\n'), std::string::npos) << enum_error;
    EXPECT_EQ(enum_error.find('\0'), std::string::npos);
    EXPECT_NE(enum_error.find("is \"ms\\x0aaa\\x00\""), std::string::npos) << enum_error;
    // A caption's name may hold a line break; only a NUL is refused.
    EXPECT_EQ(SceneError("[actor.name]\n").second.find("(ok)"), std::string::npos);
}

// ---- The camera: every direction gives a valid view (the views straight down rendered blank).

// The view is finite and a rotation plus a translation, and the target lands at the centre of
// the image, in front of the eye.
void ExpectValidView(const scene::Camera& camera, const std::string& what) {
    SCOPED_TRACE(what);
    const Eigen::Matrix4d view = camera.View();
    ASSERT_TRUE(view.allFinite()) << view;
    const Eigen::Matrix3d r = view.topLeftCorner<3, 3>();
    EXPECT_TRUE((r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-9)) << r;
    EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
    const Eigen::Vector4d clip =
        camera.Projection(16.0 / 9, false) * view * camera.target.homogeneous();
    ASSERT_GT(clip.w(), 0);
    EXPECT_NEAR(clip.x() / clip.w(), 0, 1e-6);
    EXPECT_NEAR(clip.y() / clip.w(), 0, 1e-6);
}

TEST(Camera, EveryDirectionGivesAnOrthonormalViewWithTheTargetAtTheCentre) {
    scene::Bounds box;
    box.min = math::Vec3(-0.5, 0, -0.5);
    box.max = math::Vec3(0.5, 1.8, 0.5);
    const double elevations[] = {-90, -89.9999999, -89,        -45, -12, -0.0, 0,    12,
                                 45,  89,          89.9999999, 90,  135, 270,  -270, 1e6};
    for (auto kind : {scene::CameraRig::Kind::kFit, scene::CameraRig::Kind::kOrbit,
                      scene::CameraRig::Kind::kFollow}) {
        for (double az = -180; az <= 180; az += 22.5) {
            for (double el : elevations) {
                scene::CameraRig rig;
                rig.kind = kind;
                rig.azimuth_deg = az;
                rig.auto_azimuth = false;
                rig.elevation_deg = el;
                if (kind == scene::CameraRig::Kind::kOrbit) rig.distance_m = 4.0;
                const scene::Camera camera = scene::EvaluateRig(rig, box, 16.0 / 9);
                ExpectValidView(camera,
                                fmt::format("rig {} az {} el {}", static_cast<int>(kind), az, el));
            }
        }
    }
    // Straight down, the image's up keeps the azimuth: away from its side, as just short of 90.
    for (double az : {0.0, 35.0, 90.0, -120.0}) {
        scene::CameraRig rig;
        rig.kind = scene::CameraRig::Kind::kOrbit;
        rig.azimuth_deg = az;
        auto up_at = [&](double el) -> math::Vec3 {
            rig.elevation_deg = el;
            return scene::EvaluateRig(rig, box, 1.0).View().block<1, 3>(1, 0).transpose();
        };
        EXPECT_GT(up_at(90).dot(up_at(89.9)), 0.999) << az;
        EXPECT_GT(up_at(-90).dot(up_at(-89.9)), 0.999) << az;
    }
    // Lookat pairs straight down and up, near the position limit and a micrometre apart.
    const std::pair<math::Vec3, math::Vec3> pairs[] = {
        {{0, 10, 0}, {0, 0, 0}},         {{0, -10, 0}, {0, 0, 0}},
        {{3, 5, -2}, {3, -1, -2}},       {{0, 1e6, 0}, {0, -1e6, 0}},
        {{1e6, 1e6, 1e6}, {-1e6, 0, 0}}, {{0, 1, 0}, {0, 1 + 2e-6, 0}},
        {{1, 1, 1}, {1 + 2e-6, 1, 1}},   {{0, 0, 5}, {0, 0, -5}}};
    for (const auto& [eye, target] : pairs) {
        scene::CameraRig rig;
        rig.kind = scene::CameraRig::Kind::kLookAt;
        rig.eye = eye;
        rig.target = target;
        ASSERT_TRUE(scene::CheckRig(rig, box));
        ExpectValidView(scene::EvaluateRig(rig, box, 16.0 / 9),
                        fmt::format("eye [{} {} {}] target [{} {} {}]", eye.x(), eye.y(), eye.z(),
                                    target.x(), target.y(), target.z()));
    }
}

}  // namespace
}  // namespace mocap::spec
