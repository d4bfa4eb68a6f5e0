// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/sampling.h"

#include <gtest/gtest.h>

#include "anim_test_util.h"
#include "test_support.h"

namespace mocap::anim {
namespace {

using math::Quat;
using math::Vec3;
using ::mocap::testing::QuatNear;
using ::mocap::testing::VecNear;

testing::Built TwoBones() {
    return testing::Build(testing::Asf(testing::Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rx ry rz") +
                                           testing::Bone("b", "0 1 0", 1, "0 0 0 XYZ", "rx"),
                                       "  root a\n  a b\n"));
}

TEST(SampleClip, AtFrameTimesReproducesFrames) {
    const auto b = TwoBones();
    const Clip clip = testing::BuildAmc(
        b, "1\nroot 1 2 3 10 20 30\na 5 6 7\nb 8\n2\nroot 4 5 6 40 50 60\na 1 2 3\nb 9\n", 10.0);
    LocalPose sampled(b.skeleton);
    LocalPose frame(b.skeleton);
    for (int f = 0; f < 2; ++f) {
        SampleClip(b.skeleton, clip, f / 10.0, &sampled);
        clip.GetFrame(b.skeleton, f, &frame);
        for (int i = 0; i < 3; ++i)
            EXPECT_TRUE(QuatNear(sampled.rotations[i], frame.rotations[i], 0));
        EXPECT_TRUE(VecNear(sampled.translations[0], frame.translations[0], 0));
    }
    // Outside the clip, time clamps.
    SampleClip(b.skeleton, clip, 99.0, &sampled);
    EXPECT_TRUE(VecNear(sampled.translations[0], Vec3(4, 5, 6), 0));
    SampleClip(b.skeleton, clip, -1.0, &sampled);
    EXPECT_TRUE(VecNear(sampled.translations[0], Vec3(1, 2, 3), 0));
}

TEST(SampleClip, MidpointSlerpIsTheKnownRotationAndTranslationsLerp) {
    const auto b = TwoBones();
    // a: 0 -> 90 degrees about z; the midpoint is 45 degrees about z. b: one dof, 10 -> 30.
    const Clip clip = testing::BuildAmc(
        b, "1\nroot 0 0 0 0 0 0\na 0 0 0\nb 10\n2\nroot 2 4 -6 0 0 0\na 0 0 90\nb 30\n", 120.0);
    LocalPose pose(b.skeleton);
    SampleClip(b.skeleton, clip, 0.5 / 120.0, &pose);
    EXPECT_TRUE(
        QuatNear(pose.rotations[1], Quat(Eigen::AngleAxisd(math::kPi / 4, Vec3::UnitZ())), 1e-12));
    EXPECT_TRUE(QuatNear(pose.rotations[2],
                         Quat(Eigen::AngleAxisd(math::DegToRad(20), Vec3::UnitX())), 1e-12));
    EXPECT_TRUE(VecNear(pose.translations[0], Vec3(1, 2, -3) * b.skeleton.scale(), 1e-12));
    // A single-dof bone interpolates its angle linearly: at r = 0.25, 15 degrees.
    SampleClip(b.skeleton, clip, 0.25 / 120.0, &pose);
    EXPECT_TRUE(QuatNear(pose.rotations[2],
                         Quat(Eigen::AngleAxisd(math::DegToRad(15), Vec3::UnitX())), 1e-12));
}

// 170 and -170 degrees about x are 20 degrees apart the short way (through 180): the midpoint
// is 180, not 0.
TEST(SampleClip, TakesTheShortArc) {
    const auto b = TwoBones();
    const Clip clip = testing::BuildAmc(
        b, "1\nroot 0 0 0 0 0 0\na 170 0 0\nb 0\n2\nroot 0 0 0 0 0 0\na -170 0 0\nb 0\n", 1.0);
    LocalPose pose(b.skeleton);
    SampleClip(b.skeleton, clip, 0.5, &pose);
    EXPECT_TRUE(
        QuatNear(pose.rotations[1], Quat(Eigen::AngleAxisd(math::kPi, Vec3::UnitX())), 1e-12));
    EXPECT_NEAR(pose.rotations[1].norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace mocap::anim
