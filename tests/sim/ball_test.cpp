// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The ball's flight: held, released at a source time, ballistic in source time, the same arc
// under every warp; the automatic release rule on the CMU throw (shoot.amc, hand-marked release
// at source frame 126) and on the demo throw (generator's release at frame 221).
#include "sim/ball.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "anim/anim_test_util.h"
#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "anim/time_map.h"
#include "test_support.h"

namespace mocap::sim {
namespace {

using anim::TimeMap;
using anim::WarpStep;
using anim::testing::Loaded;
using math::Vec3;

constexpr int kShootRelease = 126;  // source frame, marked by hand on the reference clip

// The ball's centre at source time s.
Vec3 BallAt(const Loaded& c, const BallFlight& ball, double s) {
    anim::LocalPose local(c.skeleton);
    anim::WorldPose world(c.skeleton);
    anim::SampleClip(c.skeleton, c.clip, s, &local);
    anim::ForwardKinematics(c.skeleton, local, &world);
    return ball.Position(s, world);
}

// The demo's throw (data/), released by the generator at source frame 221.
Loaded DemoThrow() {
    return anim::testing::LoadFiles(testing::DataDir() + "/skeleton.asf",
                                    testing::DataDir() + "/throw.amc");
}

BallFlight Flight(const Loaded& c, BallParams params) {
    auto ball = BallFlight::Create(c.skeleton, c.clip, params);
    EXPECT_TRUE(ball) << ball.error().ToString();
    return std::move(*ball);
}

// One block per way the parameters are wrong on their own: the message names the quantity and
// the value, and no command-line flag (the same values come from scene files).
TEST(BallParams, Validate) {
    auto fails = [](const BallParams& params, const std::string& fragment) {
        ::mocap::testing::ExpectDomainError(params.Validate(), fragment);
    };
    auto with = [](auto change) {
        BallParams params;
        change(params);
        return params;
    };
    const double nan = std::nan("");
    {
        fails(with([](BallParams& p) { p.radius_m = 20; }), "ball radius 20 m is outside 0..10 m");
    }
    {
        fails(with([](BallParams& p) { p.radius_m = 0; }), "ball radius 0 m is outside");
    }
    {
        fails(with([](BallParams& p) { p.radius_m = -0.1; }), "ball radius -0.1 m is outside");
    }
    {
        fails(with([&](BallParams& p) { p.radius_m = nan; }), "ball radius nan m is outside");
    }
    {
        fails(with([](BallParams& p) { p.gravity = -1; }), "gravity -1 m/s² is outside 0..1000");
    }
    {
        fails(with([](BallParams& p) { p.gravity = 1001; }), "gravity 1001 m/s² is outside");
    }
    {
        fails(with([&](BallParams& p) { p.gravity = nan; }), "gravity nan m/s² is outside");
    }
    {
        fails(with([](BallParams& p) { p.restitution = 1.5; }),
              "restitution 1.5 is outside 0..0.99");
    }
    {
        fails(with([](BallParams& p) { p.restitution = 1; }), "restitution 1 is outside 0..0.99");
    }
    {
        fails(with([](BallParams& p) { p.restitution = -0.5; }), "restitution -0.5 is outside");
    }
    {
        fails(with([&](BallParams& p) { p.restitution = nan; }), "restitution nan is outside");
    }
    {
        fails(with([&](BallParams& p) { p.offset = Vec3(0, nan, 0); }),
              "ball offset 0,nan,0 m is not finite");
    }
    // The bounds themselves are valid.
    EXPECT_TRUE(BallParams{}.Validate());
    EXPECT_TRUE(with([](BallParams& p) {
                    p.radius_m = kMaxBallRadius;
                    p.gravity = kMaxGravity;
                    p.restitution = kMaxRestitution;
                }).Validate());
    EXPECT_TRUE(with([](BallParams& p) { p.gravity = 0; }).Validate());
}

// Create checks the parameters first, then what needs the clip.
TEST(Ball, CreateRejectsBadParametersAndAReleaseOutsideTheClip) {
    const Loaded c = DemoThrow();
    {
        BallParams params;
        params.restitution = 1;
        auto ball = BallFlight::Create(c.skeleton, c.clip, params);
        ASSERT_FALSE(ball);
        EXPECT_EQ(ball.error().kind(), core::ErrorKind::kUsage);
        EXPECT_NE(ball.error().message().find("restitution 1 is outside"), std::string::npos);
    }
    {
        BallParams params;
        params.release_s = 99;
        auto ball = BallFlight::Create(c.skeleton, c.clip, params);
        ASSERT_FALSE(ball);
        EXPECT_EQ(ball.error().kind(), core::ErrorKind::kUsage);
        const std::string& message = ball.error().message();
        EXPECT_EQ(message.rfind("release at 99 s is outside the clip (expected 0 to ", 0), 0u)
            << message;
    }
}

TEST(Ball, AutomaticReleaseFindsTheHandMarkedFrameOfTheReferenceThrow) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const Loaded c = anim::testing::LoadFiles(dir + "/skeleton.asf", dir + "/shoot.amc");
    const BallFlight ball = Flight(c, {});
    ASSERT_TRUE(ball.release());
    EXPECT_TRUE(ball.release()->automatic);
    const double frame = ball.release()->source_s * c.clip.fps();
    // "Within a few source frames"; the rule finds it exactly. The fastest hand speed (the
    // follow-through) is near frame 224, the obvious but wrong answer.
    EXPECT_NEAR(frame, kShootRelease, 3.0);
}

TEST(Ball, AutomaticReleaseFindsTheDemoThrowsRelease) {
    const Loaded c = DemoThrow();
    const BallFlight ball = Flight(c, {});
    ASSERT_TRUE(ball.release());
    EXPECT_NEAR(ball.release()->source_s * c.clip.fps(), 221, 2.0);  // data/generator
    EXPECT_NEAR(ball.release()->velocity.norm(), 10.7, 0.5);         // generator: 10.7 m/s
}

// Every warp shows the same arc: resample to N frames and speed changes of the reference throw.
TEST(Ball, FlightIsTheSameInEveryWarpAndFollowsTheParabola) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const Loaded c = anim::testing::LoadFiles(dir + "/skeleton.asf", dir + "/shoot.amc");
    BallParams params;
    params.release_s = kShootRelease / c.clip.fps();
    params.floor_y = -100;  // no landing inside the clip: pure parabola after the release
    const BallFlight ball = Flight(c, params);
    const Release& release = *ball.release();
    EXPECT_GT(release.velocity.norm(), 0.5);  // it leaves the hand moving
    const double g = params.gravity;

    std::vector<std::pair<std::string, std::vector<WarpStep>>> warps;
    for (int n : {100, 329, 550, 600, 1000, 2000}) {
        WarpStep step;
        step.kind = WarpStep::Kind::kResample;
        step.frames = n;
        warps.push_back({"resample " + std::to_string(n), {step}});
    }
    for (double speed : {0.25, 1.0, 4.0}) {
        WarpStep step;
        step.kind = WarpStep::Kind::kSpeed;
        step.speed = speed;
        warps.push_back({"speed " + std::to_string(speed), {step}});
    }
    // Source time (rounded to 1e-12 s) -> the ball there, from the first warp that showed it.
    std::map<long long, std::pair<Vec3, std::string>> seen;
    int shared = 0;
    const double fps = c.clip.fps();
    for (const auto& [name, steps] : warps) {
        auto map = TimeMap::Build(steps, c.clip.duration(), fps, fps);
        ASSERT_TRUE(map) << name;
        const int frames = map->FrameCount(fps);
        std::vector<double> times;
        std::vector<Vec3> points;
        for (int k = 0; k < frames; ++k) {
            const double s = map->Map(k / fps);
            const Vec3 p = BallAt(c, ball, s);
            times.push_back(s);
            points.push_back(p);
            const long long key = std::llround(s * 1e12);
            auto [it, inserted] = seen.insert({key, {p, name}});
            if (!inserted) {
                ++shared;
                EXPECT_LT((it->second.first - p).norm(), 1e-9)
                    << name << " and " << it->second.second << " at s = " << s;
            }
        }
        // After the release: uniform steps in source time have second differences of exactly
        // (0, -g, 0) * dt^2 (a parabola), whatever the output rate.
        int checked = 0;
        for (int k = 1; k + 1 < frames; ++k) {
            if (times[k - 1] <= release.source_s) continue;
            const double dt = times[k] - times[k - 1];
            if (dt <= 0 || std::abs((times[k + 1] - times[k]) - dt) > 1e-9) continue;
            const Vec3 second = (points[k + 1] - 2 * points[k] + points[k - 1]) / (dt * dt);
            EXPECT_LT((second - Vec3(0, -g, 0)).norm(), 1e-3) << name << " frame " << k;
            ++checked;
        }
        EXPECT_GT(checked, 10) << name;
    }
    EXPECT_GT(shared, 100);  // the warps do meet at many source times
}

TEST(Ball, IsHeldAtTheBoneMiddleUntilTheReleaseThenLeavesWithTheHandsVelocity) {
    const Loaded c = DemoThrow();
    BallParams params;
    params.release_s = 221 / c.clip.fps();
    const BallFlight ball = Flight(c, params);
    const int b = c.skeleton.Find("rfingers");
    const int p = c.skeleton.parents()[b];
    anim::LocalPose local(c.skeleton);
    anim::WorldPose world(c.skeleton);
    for (int f : {0, 100, 221}) {
        const double s = f / c.clip.fps();
        anim::SampleClip(c.skeleton, c.clip, s, &local);
        anim::ForwardKinematics(c.skeleton, local, &world);
        const Vec3 mid = 0.5 * (world.positions[b] + world.positions[p]);
        EXPECT_LT((ball.Position(s, world) - mid).norm(), 1e-12) << "frame " << f;
    }
    // Just after the release it moves on with the release velocity (continuous, no jump).
    const double s = params.release_s.value() + 1e-4;
    const Vec3 expected = ball.release()->position + ball.release()->velocity * 1e-4;
    EXPECT_LT((BallAt(c, ball, s) - expected).norm(), 1e-6);
}

TEST(Ball, LandsAndRestsOnTheFloorAndBouncesLower) {
    const Loaded c = DemoThrow();
    BallParams params;
    params.release_s = 221 / c.clip.fps();
    const BallFlight dead = Flight(c, params);
    const Vec3 end = BallAt(c, dead, c.clip.duration());
    EXPECT_NEAR(end.y(), params.radius_m, 1e-12);  // resting on the floor
    EXPECT_LT((BallAt(c, dead, c.clip.duration() - 0.2) - end).norm(), 1e-12);  // still

    params.restitution = 0.6;
    const BallFlight bouncy = Flight(c, params);
    // Heights over the flight: every local maximum after the first landing is lower than the
    // one before, never below the floor, and it ends at rest on the floor.
    std::vector<double> apexes;
    double previous = 1e9, before = 1e9, min_y = 1e9;
    for (double s = params.release_s.value(); s <= c.clip.duration(); s += 1e-3) {
        const double y = BallAt(c, bouncy, s).y();
        min_y = std::min(min_y, y);
        if (previous > before && previous > y) apexes.push_back(previous);
        before = previous;
        previous = y;
    }
    EXPECT_GE(min_y, params.radius_m - 1e-9);
    ASSERT_GE(apexes.size(), 2u);
    for (std::size_t i = 1; i < apexes.size(); ++i) EXPECT_LT(apexes[i], apexes[i - 1]);
}

// Found by settings_fuzz: a subnormal gravity makes the landing time overflow. The ball then
// flies on, at a finite place in every frame, automatic release or not.
TEST(Ball, AGravityTooWeakToLandInAnyTimeStaysFinite) {
    const Loaded c = DemoThrow();
    for (const double g : {4.9e-324, 1e-300, 1e-30}) {
        for (const bool automatic : {true, false}) {
            BallParams params;
            params.gravity = g;
            if (!automatic) params.release_s = 221 / c.clip.fps();
            const BallFlight ball = Flight(c, params);
            for (double s = 0; s <= c.clip.duration(); s += 0.05) {
                EXPECT_TRUE(BallAt(c, ball, s).allFinite()) << "g " << g << " at " << s << " s";
            }
        }
    }
}

TEST(Ball, AMissingBoneNamesTheHandBones) {
    const Loaded c = DemoThrow();
    BallParams params;
    params.bone = "rpaw";
    auto ball = BallFlight::Create(c.skeleton, c.clip, params);
    ASSERT_FALSE(ball);
    EXPECT_EQ(ball.error().kind(), core::ErrorKind::kUsage);
    EXPECT_NE(ball.error().message().find("no bone 'rpaw'"), std::string::npos);
    EXPECT_NE(ball.error().message().find("rhand, rfingers, rthumb"), std::string::npos)
        << ball.error().message();
    EXPECT_EQ(ball.error().message().find("--"), std::string::npos) << ball.error().message();
}

TEST(Ball, NeverReleasedStaysInTheHand) {
    const Loaded c = DemoThrow();
    BallParams params;
    params.never_release = true;
    const BallFlight ball = Flight(c, params);
    EXPECT_FALSE(ball.release());
}

}  // namespace
}  // namespace mocap::sim
