// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The default framing (scene/framing.h) over whole clips: every joint of every frame inside the
// image, the actor large (its on-screen height measured by projecting its joints with each
// frame's camera), clips in place framed still, travelling clips followed smoothly.
#include "scene/framing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "app/stage_loader.h"
#include "spec/warp_text.h"
#include "test_support.h"

namespace mocap::scene {
namespace {

constexpr double kAspect = 16.0 / 9;

Stage Load(const std::string& skeleton, const std::string& motion,
           const std::vector<anim::WarpStep>& steps = {}) {
    spec::ActorSpec actor;
    actor.skeleton_path = skeleton;
    actor.motion_path = motion;
    actor.load.quiet = true;
    actor.warp.steps = steps;
    auto stage = app::LoadStage({actor}, 30.0);
    EXPECT_TRUE(stage) << stage.error().ToString();
    return std::move(*stage);
}

struct OnScreen {
    double lowest_share = 1;    // the smallest on-screen height over the clip / image height
    double median_share = 0;    // its median
    double farthest_ndc = 0;    // the largest |x| or |y| of a joint in normalized device coords
    bool still = true;          // one camera for every frame
    double largest_jerk_m = 0;  // the largest second difference of the eye between frames
};

// Projects every joint of every output frame with that frame's camera.
OnScreen Measure(Stage& stage, const Framing& framing) {
    OnScreen out;
    std::vector<double> shares;
    std::vector<math::Vec3> eyes;
    for (int k = 0; k < stage.frames(); ++k) {
        const Camera camera = framing.At(k);
        const Eigen::Matrix4d m = camera.Projection(kAspect, false) * camera.View();
        double top = -1e9, bottom = 1e9;
        stage.JointPositions(k, [&](const math::Vec3& p) {
            const Eigen::Vector4d c = m * p.homogeneous();
            const double x = c.x() / c.w(), y = c.y() / c.w();
            out.farthest_ndc = std::max({out.farthest_ndc, std::abs(x), std::abs(y)});
            top = std::max(top, y);
            bottom = std::min(bottom, y);
        });
        shares.push_back((top - bottom) / 2);
        eyes.push_back(camera.eye);
        if ((camera.eye - eyes.front()).norm() > 1e-12) out.still = false;
    }
    for (std::size_t k = 2; k < eyes.size(); ++k) {
        out.largest_jerk_m =
            std::max(out.largest_jerk_m, (eyes[k] - 2 * eyes[k - 1] + eyes[k - 2]).norm());
    }
    out.lowest_share = *std::min_element(shares.begin(), shares.end());
    std::nth_element(shares.begin(), shares.begin() + shares.size() / 2, shares.end());
    out.median_share = shares[shares.size() / 2];
    return out;
}

// What the README promises of the default framing: no joint near the image's edge, the actor's
// on-screen height over half the image's (median over the clip; over 40% at every frame,
// crouches included), and a followed camera that glides (no change of velocity over 1 cm per
// frame, a cut excepted).
void ExpectLargeAndWhole(const OnScreen& s, const std::string& clip, bool with_cut = false) {
    SCOPED_TRACE(clip);
    EXPECT_LT(s.farthest_ndc, 0.85) << "a joint is near the frame's edge";
    EXPECT_GT(s.median_share, 0.55) << "the actor is small";
    EXPECT_GT(s.lowest_share, 0.4) << "the actor is small in some frame";
    EXPECT_LT(s.median_share, 0.8) << "the actor is cramped";
    if (!with_cut) {
        EXPECT_LT(s.largest_jerk_m, 0.01) << "the camera jerks";
    }
}

TEST(Framing, OwnThrowInPlaceIsFramedStillAndLarge) {
    Stage stage = Load(testing::DataDir() + "/skeleton.asf", testing::DataDir() + "/throw.amc");
    const Framing framing = Framing::Plan(stage, CameraRig{}, kAspect);
    EXPECT_FALSE(framing.following());
    const OnScreen s = Measure(stage, framing);
    EXPECT_TRUE(s.still);
    ExpectLargeAndWhole(s, "throw");
}

TEST(Framing, LongRunIsFollowedSmoothlyAndCutWithItsLoop) {
    // Three laps of the 4 s loop: 13 m each, and a jump back to the start between laps.
    auto parsed = spec::ParseStep(anim::WarpStep::Kind::kLoop, "0:479fx3");
    ASSERT_TRUE(parsed) << parsed.error().ToString();
    Stage stage =
        Load(testing::DataDir() + "/skeleton.asf", testing::DataDir() + "/run.amc", {*parsed});
    const Framing framing = Framing::Plan(stage, CameraRig{}, kAspect);
    EXPECT_TRUE(framing.following());
    const OnScreen s = Measure(stage, framing);
    ExpectLargeAndWhole(s, "run x3", /*with_cut=*/true);
    // Between laps the eye jumps back with the runner (a cut); otherwise it glides: the
    // largest change of its velocity, a jump aside, is the cut's.
    EXPECT_GT(s.largest_jerk_m, 5.0);
    int cuts = 0;
    for (int k = 2; k < stage.frames(); ++k) {
        const math::Vec3 d = framing.At(k).eye - 2 * framing.At(k - 1).eye + framing.At(k - 2).eye;
        if (d.norm() > 0.02) ++cuts;
    }
    EXPECT_LE(cuts, 2 * 2) << "each of the two cuts touches two second differences";
}

// Place gives a frame its camera, and a followed clip's floor square travels with the target
// (a still camera leaves the square where it was).
TEST(Framing, PlaceMovesTheFloorSquareOnlyWhenFollowing) {
    Stage run = Load(testing::DataDir() + "/skeleton.asf", testing::DataDir() + "/run.amc");
    const Framing followed = Framing::Plan(run, CameraRig{}, kAspect);
    ASSERT_TRUE(followed.following());
    FrameScene scene;
    const int k = run.frames() - 1;
    followed.Place(k, &scene);
    EXPECT_EQ(scene.camera.eye, followed.At(k).eye);
    EXPECT_EQ(scene.floor_center, followed.At(k).target);
    Stage throw_stage =
        Load(testing::DataDir() + "/skeleton.asf", testing::DataDir() + "/throw.amc");
    const Framing still = Framing::Plan(throw_stage, CameraRig{}, kAspect);
    ASSERT_FALSE(still.following());
    scene.floor_center = math::Vec3(1, 2, 3);
    still.Place(0, &scene);
    EXPECT_EQ(scene.camera.eye, still.At(0).eye);
    EXPECT_EQ(scene.floor_center, math::Vec3(1, 2, 3));
}

TEST(Framing, ReferenceClipsAreWholeAndLarge) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const char* amc : {"walk.amc", "running.amc", "shoot.amc", "punch_kick.amc"}) {
        Stage stage = Load(dir + "/skeleton.asf", dir + "/" + amc);
        ExpectLargeAndWhole(Measure(stage, Framing::Plan(stage, CameraRig{}, kAspect)), amc);
    }
    Stage cmu07 = Load(dir + "/cmu_07/07-walk.asf", dir + "/cmu_07/07_12-walk.amc");
    ExpectLargeAndWhole(Measure(cmu07, Framing::Plan(cmu07, CameraRig{}, kAspect)), "07_12");
    for (const char* bvh : {"01_01.bvh", "walk_normal.bvh", "example.bvh"}) {
        Stage stage = Load(dir + "/bvh/" + bvh, "");
        ExpectLargeAndWhole(Measure(stage, Framing::Plan(stage, CameraRig{}, kAspect)), bvh);
    }
}

TEST(Framing, SeveralActorsAreFramedOnTheActorsNotTheirBalls) {
    spec::ActorSpec a;
    a.skeleton_path = testing::DataDir() + "/skeleton.asf";
    a.motion_path = testing::DataDir() + "/throw.amc";
    a.load.quiet = true;
    a.ball.enabled = true;
    spec::ActorSpec b = a;
    b.look.placement.offset_m = math::Vec3(1.8, 0, 0);
    auto stage = app::LoadStage({a, b}, 30.0);
    ASSERT_TRUE(stage) << stage.error().ToString();
    const Framing framing = Framing::Plan(*stage, CameraRig{}, kAspect);
    const OnScreen s = Measure(*stage, framing);
    EXPECT_LT(s.farthest_ndc, 0.98);
    EXPECT_GT(s.median_share, 0.4) << "two actors side by side, balls landing 15 m away";
    // The box framed holds the actors, not the landing spots far down the throw.
    EXPECT_LT(framing.box().size().z(), 4.0);
}

}  // namespace
}  // namespace mocap::scene
