// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/forward_kinematics.h"

#include <gtest/gtest.h>

#include "anim_test_util.h"
#include "test_support.h"

namespace mocap::anim {
namespace {

using math::Vec3;
using ::mocap::testing::VecNear;
using testing::Asf;
using testing::Bone;

const char* kRootIdentity = "root 0 0 0 0 0 0\n";

WorldPose PoseAt(const testing::Built& b, const std::string& amc_frame) {
    const Clip clip = testing::BuildAmc(b, "1\n" + amc_frame);
    LocalPose local(b.skeleton);
    clip.GetFrame(b.skeleton, 0, &local);
    WorldPose world(b.skeleton);
    ForwardKinematics(b.skeleton, local, &world);
    return world;
}

// A two-bone chain with known angles, positions worked out by hand:
// a = Rx(90) takes its (0,2,0) to (0,0,2); b = Rx(90) Rz(90) takes (1,0,0) to (0,0,1).
TEST(ForwardKinematics, TwoBoneChainByHand) {
    const auto b = testing::Build(Asf(
        Bone("a", "0 1 0", 2, "0 0 0 XYZ", "rx ry rz") + Bone("b", "1 0 0", 1, "0 0 0 XYZ", "rz"),
        "  root a\n  a b\n"));
    const WorldPose w = PoseAt(b, "root 1 2 3 0 0 0\na 90 0 0\nb 90\n");
    EXPECT_TRUE(VecNear(w.positions[0], Vec3(1, 2, 3), 1e-12));
    EXPECT_TRUE(VecNear(w.positions[1], Vec3(1, 2, 5), 1e-12));
    EXPECT_TRUE(VecNear(w.positions[2], Vec3(1, 2, 6), 1e-12));
}

TEST(ForwardKinematics, ZeroAnglesGiveTheRestPose) {
    const auto b = testing::Build(Asf(Bone("a", "0 1 0", 2, "0 0 30 XYZ", "rx ry rz") +
                                          Bone("b", "1 1 0", 1, "10 20 30 ZYX", "rz") +
                                          Bone("c", "0 0 -1", 0.5, "-90 0 0 XYZ", "rx"),
                                      "  root a\n  a b\n  b c\n"));
    const WorldPose w = PoseAt(b, "root 0 0 0 0 0 0\na 0 0 0\nb 0\nc 0\n");
    const Vec3 a_end(0, 2, 0);
    const Vec3 b_end = a_end + Vec3(1, 1, 0).normalized();
    EXPECT_TRUE(VecNear(w.positions[1], a_end, 1e-12));
    EXPECT_TRUE(VecNear(w.positions[2], b_end, 1e-12));
    EXPECT_TRUE(VecNear(w.positions[3], b_end + Vec3(0, 0, -0.5), 1e-12));
    const WorldPose rest = RestPose(b.skeleton);
    for (int i = 0; i < 4; ++i) EXPECT_TRUE(VecNear(rest.positions[i], w.positions[i], 1e-12));
}

// x is applied first for order XYZ; the same angles in order ZYX land elsewhere.
TEST(ForwardKinematics, RotationOrderIsTheBonesAxisOrder) {
    const std::string hierarchy = "  root a\n";
    const auto xyz = testing::Build(Asf(Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rx ry rz"), hierarchy));
    const auto zyx = testing::Build(Asf(Bone("a", "0 1 0", 1, "0 0 0 ZYX", "rx ry rz"), hierarchy));
    const std::string frame = std::string(kRootIdentity) + "a 90 90 0\n";
    // XYZ: Rx(90) takes +y to +z, then Ry(90) takes +z to +x.
    EXPECT_TRUE(VecNear(PoseAt(xyz, frame).positions[1], Vec3(1, 0, 0), 1e-12));
    // ZYX: Ry(90) leaves +y, then Rx(90) takes it to +z.
    EXPECT_TRUE(VecNear(PoseAt(zyx, frame).positions[1], Vec3(0, 0, 1), 1e-12));
}

// The dof order in the file is only the order of the values, not the rotation order.
TEST(ForwardKinematics, DofListingOrderDoesNotChangeTheRotationOrder) {
    const auto a =
        testing::Build(Asf(Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rx ry rz"), "  root a\n"));
    const auto b =
        testing::Build(Asf(Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rz ry rx"), "  root a\n"));
    const WorldPose wa = PoseAt(a, std::string(kRootIdentity) + "a 90 90 0\n");
    const WorldPose wb = PoseAt(b, std::string(kRootIdentity) + "a 0 90 90\n");
    EXPECT_TRUE(VecNear(wa.positions[1], wb.positions[1], 1e-12));
}

// The motion rotates about the axes of the bone's frame C, not the world's: with C = Rz(90),
// rx turns about the world y axis, taking +x to -z. (Ignoring C would leave +x where it is.)
TEST(ForwardKinematics, MotionRotatesInTheBonesAxisFrame) {
    const auto b = testing::Build(Asf(Bone("a", "1 0 0", 1, "0 0 90 XYZ", "rx"), "  root a\n"));
    EXPECT_TRUE(VecNear(PoseAt(b, std::string(kRootIdentity) + "a 90\n").positions[1],
                        Vec3(0, 0, -1), 1e-12));
}

// The root's orientation is its C: RX turns about C's x axis. With orientation 0 0 90, that is
// the world y axis, so a child along +x ends at -z.
TEST(ForwardKinematics, RootOrientationAndChannelOrder) {
    const auto b = testing::Build(Asf(Bone("a", "1 0 0", 1, "0 0 0 XYZ", ""), "  root a\n",
                                      "order RX RY RZ TX TY TZ\n axis XYZ\n orientation 0 0 90\n"
                                      " position 1 0 0\n"));
    const WorldPose w = PoseAt(b, "root 90 0 0 0 5 0\n");
    EXPECT_TRUE(VecNear(w.positions[0], Vec3(1, 5, 0), 1e-12));
    EXPECT_TRUE(VecNear(w.positions[1], Vec3(1, 5, -1), 1e-12));
}

TEST(ForwardKinematics, TranslationAndLengthChannels) {
    // a translates along its frame's x, which C = Rz(90) maps to world +y; then b is 1 along +x.
    const auto b = testing::Build(
        Asf(Bone("a", "1 0 0", 2, "0 0 90 XYZ", "tx l") + Bone("b", "1 0 0", 1, "0 0 0 XYZ", ""),
            "  root a\n  a b\n"));
    const WorldPose w = PoseAt(b, std::string(kRootIdentity) + "a 3 0.5\n");
    // start_a = (0,3,0); end_a = start + (2 + 0.5) * (1,0,0); b follows.
    EXPECT_TRUE(VecNear(w.positions[1], Vec3(2.5, 3, 0), 1e-12));
    EXPECT_TRUE(VecNear(w.positions[2], Vec3(3.5, 3, 0), 1e-12));
}

// On every frame of every reference clip, FK keeps each bone's length (1e-9 relative).
TEST(ForwardKinematics, PreservesBoneLengthsOnReferenceClips) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const auto& [asf, amc] : testing::kReferenceClips) {
        auto raw = acclaim::ReadAsfFile(dir + "/" + asf);
        ASSERT_TRUE(raw);
        auto skeleton = BuildSkeleton(*raw, raw->DefaultScale());
        ASSERT_TRUE(skeleton);
        auto motion = acclaim::ReadAmcFile(dir + "/" + amc, *raw);
        ASSERT_TRUE(motion);
        auto clip = BuildClip(*skeleton, *motion);
        ASSERT_TRUE(clip);
        LocalPose local(*skeleton);
        WorldPose world(*skeleton);
        double worst = 0;
        for (int f = 0; f < clip->num_frames(); ++f) {
            clip->GetFrame(*skeleton, f, &local);
            ForwardKinematics(*skeleton, local, &world);
            for (int b = 1; b < skeleton->num_bones(); ++b) {
                const double length = skeleton->bone(b).length;
                const double got =
                    (world.positions[b] - world.positions[skeleton->parents()[b]]).norm();
                worst = std::max(worst, std::abs(got - length) / length);
            }
            // Orientations stay unit quaternions.
            for (const math::Quat& q : world.orientations) ASSERT_NEAR(q.norm(), 1.0, 1e-12);
        }
        EXPECT_LT(worst, 1e-9) << amc;
    }
}

}  // namespace
}  // namespace mocap::anim
