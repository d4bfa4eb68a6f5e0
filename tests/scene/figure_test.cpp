// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The figure's look, without GL: which bone is which (anim/bone_roles.h) on CMU's ASF and on
// BVH files named and structured otherwise; the mannequin's radii (scene/frame_scene.h): a
// limb's bones meet at their joint with one radius, and everything scales with the skeleton;
// the trails' and contacts' sampling and rule (scene/trails.h), a pure function of the frame;
// and the look presets (spec/look_preset.h), which never override what was given.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "anim/bone_roles.h"
#include "app/actor_loader.h"
#include "app/stage_loader.h"
#include "scene/frame_scene.h"
#include "scene/trails.h"
#include "spec/flag_reader.h"
#include "spec/look_preset.h"
#include "test_support.h"

namespace mocap {
namespace {

using anim::BodySide;
using anim::BoneClass;

anim::Skeleton LoadSkeleton(const std::string& path, const std::string& motion = "",
                            std::optional<double> scale = std::nullopt) {
    spec::LoadSpec load;
    load.quiet = true;
    load.scale = scale;
    auto actor = app::LoadActor(path, motion, load);
    EXPECT_TRUE(actor) << actor.error().ToString();
    return std::move(actor->skeleton);
}

// name -> {class, side} for every bone named in `expected`.
void ExpectRoles(const anim::Skeleton& skeleton,
                 const std::map<std::string, anim::BoneRole>& expected) {
    const std::vector<anim::BoneRole> roles = anim::ClassifyBones(skeleton);
    for (const auto& [name, role] : expected) {
        const int b = skeleton.Find(name);
        ASSERT_GE(b, 0) << name;
        EXPECT_EQ(static_cast<int>(roles[b].bone_class), static_cast<int>(role.bone_class)) << name;
        EXPECT_EQ(static_cast<int>(roles[b].side), static_cast<int>(role.side)) << name;
    }
}

constexpr auto L = BodySide::kLeft;
constexpr auto R = BodySide::kRight;
constexpr auto C = BodySide::kCentre;

TEST(BoneRoles, CmuAsfBonesAreClassifiedBySide) {
    const anim::Skeleton s = LoadSkeleton(testing::DataDir() + "/skeleton.asf");
    ExpectRoles(s,
                {{"lhipjoint", {BoneClass::kPelvis, L}},  {"lfemur", {BoneClass::kThigh, L}},
                 {"ltibia", {BoneClass::kShin, L}},       {"lfoot", {BoneClass::kFoot, L}},
                 {"ltoes", {BoneClass::kToe, L}},         {"rfemur", {BoneClass::kThigh, R}},
                 {"rtibia", {BoneClass::kShin, R}},       {"lowerback", {BoneClass::kTorso, C}},
                 {"upperback", {BoneClass::kTorso, C}},   {"thorax", {BoneClass::kTorso, C}},
                 {"lowerneck", {BoneClass::kNeck, C}},    {"upperneck", {BoneClass::kNeck, C}},
                 {"head", {BoneClass::kHead, C}},         {"lclavicle", {BoneClass::kShoulder, L}},
                 {"lhumerus", {BoneClass::kUpperArm, L}}, {"lradius", {BoneClass::kForearm, L}},
                 {"lwrist", {BoneClass::kHand, L}},       {"lhand", {BoneClass::kFinger, L}},
                 {"lfingers", {BoneClass::kFinger, L}},   {"lthumb", {BoneClass::kFinger, L}},
                 {"rhumerus", {BoneClass::kUpperArm, R}}, {"rradius", {BoneClass::kForearm, R}}});
}

TEST(BoneRoles, BvhBonesNamedAfterTheirStartJointAreClassifiedByStructure) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    // example.bvh: joints named where a segment starts (LeftHip is the thigh, LeftShoulder the
    // upper arm), connectors for offsets, a long collar connector.
    ExpectRoles(LoadSkeleton(dir + "/bvh/example.bvh"),
                {{"LeftHip", {BoneClass::kThigh, L}},
                 {"LeftKnee", {BoneClass::kShin, L}},
                 {"LeftAnkle", {BoneClass::kFoot, L}},
                 {"Hips>LeftHip", {BoneClass::kPelvis, L}},
                 {"LeftCollar", {BoneClass::kShoulder, L}},
                 {"Chest>LeftCollar", {BoneClass::kShoulder, L}},
                 {"LeftShoulder", {BoneClass::kUpperArm, L}},
                 {"LeftElbow", {BoneClass::kForearm, L}},
                 {"LeftWrist", {BoneClass::kHand, L}},
                 {"RightElbow", {BoneClass::kForearm, R}},
                 {"Hips>Chest", {BoneClass::kTorso, C}},
                 {"Neck", {BoneClass::kNeck, C}},
                 {"Head", {BoneClass::kHead, C}}});
    // 01_01.bvh: CMU's own BVH naming (LeftUpLeg, LeftArm, LeftShoulder is the clavicle).
    ExpectRoles(LoadSkeleton(dir + "/bvh/01_01.bvh"),
                {{"LeftUpLeg", {BoneClass::kThigh, L}},
                 {"LeftLeg", {BoneClass::kShin, L}},
                 {"LeftFoot", {BoneClass::kFoot, L}},
                 {"LeftToeBase", {BoneClass::kToe, L}},
                 {"RightArm", {BoneClass::kUpperArm, R}},
                 {"RightForeArm", {BoneClass::kForearm, R}},
                 {"RightShoulder", {BoneClass::kShoulder, R}}});
}

TEST(ActorBody, LimbsAndSpineMeetTheirNextBoneWithOneRadius) {
    const anim::Skeleton s = LoadSkeleton(testing::DataDir() + "/skeleton.asf");
    const scene::ActorBody body = scene::MakeActorBody(s, scene::ActorStyle{});
    for (const auto& [parent, child] :
         std::vector<std::pair<std::string, std::string>>{{"lfemur", "ltibia"},
                                                          {"ltibia", "lfoot"},
                                                          {"lfoot", "ltoes"},
                                                          {"lhumerus", "lradius"},
                                                          {"lradius", "lwrist"},
                                                          {"lowerback", "upperback"},
                                                          {"upperback", "thorax"},
                                                          {"lhipjoint", "lfemur"},
                                                          {"rclavicle", "rhumerus"}}) {
        SCOPED_TRACE(parent + " -> " + child);
        const scene::BoneRadii& p = body.radii[s.Find(parent)];
        const scene::BoneRadii& c = body.radii[s.Find(child)];
        EXPECT_GT(c.start, 0.0f);
        EXPECT_NEAR(p.end, c.start, 1e-6);
    }
    // Torso and pelvis wider than the neck; the limbs taper toward hands and feet.
    const auto start = [&](const char* name) { return body.radii[s.Find(name)].start; };
    EXPECT_GT(start("thorax"), 2 * start("lowerneck"));
    EXPECT_GT(start("lhipjoint"), start("lowerneck"));
    EXPECT_GT(start("lfemur"), start("ltibia"));
    EXPECT_GT(start("ltibia"), start("lfoot"));
    EXPECT_GT(start("lhumerus"), start("lradius"));
    EXPECT_GT(start("lradius"), start("lwrist"));
    ASSERT_GE(body.head, 0);
    EXPECT_GT(body.head_radius, start("thorax") * 0.8f);
}

TEST(ActorBody, RadiiScaleWithTheSkeleton) {
    // The same skeleton 20 times larger (a 35 m giant) is the same mannequin, 20 times larger.
    const std::string asf = testing::DataDir() + "/skeleton.asf";
    const anim::Skeleton small = LoadSkeleton(asf);
    const anim::Skeleton large = LoadSkeleton(asf, "", small.scale() * 20);
    const scene::ActorBody a = scene::MakeActorBody(small, scene::ActorStyle{});
    const scene::ActorBody b = scene::MakeActorBody(large, scene::ActorStyle{});
    for (int i = 1; i < small.num_bones(); ++i) {
        EXPECT_NEAR(b.radii[i].start, 20 * a.radii[i].start, 1e-4 * b.radii[i].start + 1e-7);
        EXPECT_NEAR(b.radii[i].end, 20 * a.radii[i].end, 1e-4 * b.radii[i].end + 1e-7);
    }
    EXPECT_NEAR(b.head_radius, 20 * a.head_radius, 1e-4);
}

TEST(ActorBody, LimbsTakeTheirSidesTintAndBlendFromTheTrunk) {
    const anim::Skeleton s = LoadSkeleton(testing::DataDir() + "/skeleton.asf");
    const scene::ActorStyle style = scene::TintedStyle({0.5f, 0.5f, 0.5f}, 1.0f);
    const scene::ActorBody body = scene::MakeActorBody(s, style);
    EXPECT_TRUE(body.color[s.Find("ltibia")].isApprox(scene::kLeftTint));
    EXPECT_TRUE(body.color[s.Find("rtibia")].isApprox(scene::kRightTint));
    EXPECT_EQ(body.color[s.Find("thorax")], style.centre);
    EXPECT_EQ(body.color[s.Find("lhipjoint")], style.centre);  // the pelvis is the trunk's
    // The thigh starts in the pelvis's colour (no seam where they cross); the shin does not
    // need to (the thigh is its colour already).
    EXPECT_EQ(body.start_color[s.Find("lfemur")], style.centre);
    EXPECT_GT(body.blend_m[s.Find("lfemur")], 0.0f);
    EXPECT_EQ(body.blend_m[s.Find("ltibia")], 0.0f);
    // One colour asked for: one colour everywhere.
    const scene::ActorBody one = scene::MakeActorBody(s, scene::TintedStyle({0.2f, 0.6f, 0.3f}, 0));
    for (int b = 1; b < s.num_bones(); ++b) {
        EXPECT_EQ(one.color[b], Eigen::Vector3f(0.2f, 0.6f, 0.3f)) << s.bone(b).name;
    }
}

TEST(Overlay, SamplesTheSourceTimeGridBelowTheFrame) {
    std::vector<double> times;
    const double step = scene::kOverlayStepS;
    scene::OverlayTimes(1.0, 3.5 * step, &times);
    // 1.0 is on the grid: it is the frame's own time, then the three grid times below.
    ASSERT_EQ(times.size(), 4u);
    EXPECT_DOUBLE_EQ(times[0], 1.0);
    EXPECT_NEAR(times[1], 1.0 - step, 1e-12);
    EXPECT_NEAR(times[3], 1.0 - 3 * step, 1e-12);
    // Between grid times the frame's time comes first and the grid follows.
    scene::OverlayTimes(0.5 + 0.004, 3 * step, &times);
    EXPECT_DOUBLE_EQ(times[0], 0.504);
    EXPECT_NEAR(times[1], 0.5, 1e-12);
    // Nothing before the clip's start.
    scene::OverlayTimes(1.5 * step, 1.0, &times);
    EXPECT_EQ(times.back(), 0.0);
    EXPECT_EQ(times.size(), 3u);
    // A long window is sampled coarser, at most kMaxOverlaySteps steps.
    scene::OverlayTimes(60.0, 60.0, &times);
    EXPECT_LE(times.size(), static_cast<std::size_t>(scene::kMaxOverlaySteps) + 2);
    EXPECT_NEAR(times[1] - times[2], 60.0 / scene::kMaxOverlaySteps, 1e-9);
    EXPECT_GT(scene::AgeOpacity(0.1, 1.0), scene::AgeOpacity(0.5, 1.0));
    EXPECT_EQ(scene::AgeOpacity(1.0, 1.0), 0.0f);
}

TEST(Overlay, APlantedFootIsNearTheFloorAndNearlyStill) {
    const double dt = scene::kOverlayStepS;
    EXPECT_TRUE(scene::Planted({0, 0.02, 0}, {0.5 * dt, 0.02, 0}, dt, 0.06, 0.6));  // 0.5 m/s
    EXPECT_FALSE(scene::Planted({0, 0.02, 0}, {dt, 0.02, 0}, dt, 0.06, 0.6));       // 1 m/s
    EXPECT_FALSE(scene::Planted({0, 0.10, 0}, {0, 0.10, 0}, dt, 0.06, 0.6));        // lifted
    // A foot standing still for the window leaves one mark per step; lifted, none.
    scene::Overlay overlay;
    overlay.feet.push_back({0, 1, {1, 0, 0}});
    std::vector<double> times;
    scene::OverlayTimes(1.0, 0.1, &times);
    std::vector<std::vector<math::Vec3>> planted(times.size(), {{0, 0.08, 0}, {0.2, 0.01, 0}});
    std::vector<scene::Capsule> out;
    scene::AppendOverlay(overlay, times, planted, &out);
    EXPECT_EQ(out.size(), times.size() - 1);
    for (const scene::Capsule& c : out) EXPECT_LT(c.opacity, 1.0f);  // translucent, no shadow
    std::vector<std::vector<math::Vec3>> lifted(times.size(), {{0, 0.5, 0}, {0.2, 0.4, 0}});
    out.clear();
    scene::AppendOverlay(overlay, times, lifted, &out);
    EXPECT_TRUE(out.empty());
}

TEST(Overlay, ATrailIsAPureFunctionOfTheFrame) {
    spec::ActorSpec actor;
    actor.skeleton_path = testing::DataDir() + "/skeleton.asf";
    actor.motion_path = testing::DataDir() + "/run.amc";
    actor.load.quiet = true;
    spec::FigureSpec figure;
    figure.trail = spec::DefaultTrail();
    figure.contacts = true;
    auto stage = app::LoadStage({actor}, 30.0, nullptr, figure);
    ASSERT_TRUE(stage) << stage.error().ToString();
    scene::FrameScene first, again;
    stage->Build(40, &first);
    stage->Build(3, &again);
    stage->Build(40, &again);
    ASSERT_EQ(first.capsules.size(), again.capsules.size());
    int translucent = 0;
    for (std::size_t i = 0; i < first.capsules.size(); ++i) {
        EXPECT_EQ(first.capsules[i].start, again.capsules[i].start);
        EXPECT_EQ(first.capsules[i].end, again.capsules[i].end);
        EXPECT_EQ(first.capsules[i].opacity, again.capsules[i].opacity);
        translucent += first.capsules[i].opacity < 1.0f;
    }
    // Five joints over a second of steps, and some footprints.
    EXPECT_GE(translucent, 5 * static_cast<int>(1.0 / scene::kOverlayStepS));
    EXPECT_EQ(stage->BuiltJoints(0).size(),
              static_cast<std::size_t>(stage->actor(0).skeleton.num_bones()));
}

TEST(Overlay, ATrailNamesBonesOrParts) {
    const anim::Skeleton s = LoadSkeleton(testing::DataDir() + "/skeleton.asf");
    EXPECT_EQ(*scene::TrailJoints(s, "root"), std::vector<int>{0});
    EXPECT_EQ(scene::TrailJoints(s, "hands")->size(), 2u);
    EXPECT_EQ(*scene::TrailJoints(s, "ltibia"), std::vector<int>{s.Find("ltibia")});
    const auto unknown = scene::TrailJoints(s, "tail");
    ASSERT_FALSE(unknown);
    EXPECT_EQ(unknown.error().message(),
              "trail bone 'tail' is not in the skeleton (expected a bone name, or root, hands, "
              "feet, head, left-hand, right-hand, left-foot, right-foot)");
}

// The spec the flags make, with the preset applied, as render does.
spec::RenderSpec FromFlags(std::vector<std::string> args) {
    CLI::App app;
    spec::FlagReader flags(&app, spec::kRenderCommand);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses a stack
    app.parse(reversed);
    spec::RenderSpec spec;
    std::vector<spec::Origin> given;
    EXPECT_TRUE(flags.Apply({&spec, &spec.actors.front()}, &given));
    spec::ApplyLookPreset(&spec, given);
    return spec;
}

TEST(LookPreset, AReportIsOneFlagAndWhatIsGivenWins) {
    const spec::RenderSpec clean = FromFlags({});
    EXPECT_EQ(clean.sky.preset, scene::SkyPreset::kDay);
    EXPECT_FALSE(clean.figure.trail);
    EXPECT_FALSE(clean.figure.contacts);
    const spec::RenderSpec report = FromFlags({"--look", "report"});
    EXPECT_EQ(report.sky.preset, scene::SkyPreset::kWhite);
    EXPECT_EQ(report.actors[0].look.tint, 1.0f);
    ASSERT_TRUE(report.figure.trail);
    EXPECT_EQ(report.figure.trail->bones, (std::vector<std::string>{"root", "hands", "feet"}));
    EXPECT_TRUE(report.figure.contacts);
    EXPECT_NE(report.floor.color_a, clean.floor.color_a);
    const spec::RenderSpec mine =
        FromFlags({"--look", "report", "--sky", "dusk", "--tint", "0.2", "--trail", "head:3",
                   "--checker-colors", "#101010,#202020"});
    EXPECT_EQ(mine.sky.preset, scene::SkyPreset::kDusk);
    EXPECT_EQ(mine.actors[0].look.tint, 0.2f);
    EXPECT_EQ(mine.figure.trail->bones, std::vector<std::string>{"head"});
    EXPECT_EQ(mine.figure.trail->seconds, 3.0);
    EXPECT_NE(mine.floor.color_a, report.floor.color_a);
}

}  // namespace
}  // namespace mocap
