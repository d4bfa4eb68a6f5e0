// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/skeleton.h"

#include <gtest/gtest.h>

#include "anim_test_util.h"
#include "test_support.h"

namespace mocap::anim {
namespace {

using testing::Asf;
using testing::Bone;

TEST(BuildSkeleton, Validity) {
    const std::string asf = Asf(Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rx"), "  root a\n");
    auto raw = acclaim::ParseAsf(asf, "t.asf");
    ASSERT_TRUE(raw);
    {
        auto s = BuildSkeleton(*raw, 0.0);
        ASSERT_FALSE(s);
        EXPECT_EQ(s.error().kind(), core::ErrorKind::kUsage);
    }
    {
        auto s = BuildSkeleton(*raw, std::numeric_limits<double>::infinity());
        ASSERT_FALSE(s);
    }
    {
        RawSkeleton cyclic = *raw;
        RawBone b = cyclic.bones[0];
        b.name = "b";
        b.parent = 1;  // b is its own ancestor through itself
        cyclic.bones.push_back(b);
        auto s = BuildSkeleton(cyclic, 1.0);
        ASSERT_FALSE(s);
        EXPECT_NE(s.error().message().find("cycle"), std::string::npos);
    }
    {
        RawSkeleton no_bones = *raw;
        no_bones.bones.clear();
        EXPECT_FALSE(BuildSkeleton(no_bones, 1.0));
    }
    {
        RawSkeleton zero_dir = *raw;
        zero_dir.bones[0].direction = math::Vec3::Zero();
        auto s = BuildSkeleton(zero_dir, 1.0);
        ASSERT_FALSE(s);
        EXPECT_NE(s.error().message().find("direction"), std::string::npos);
    }
    {
        auto s = BuildSkeleton(*raw, 1.0);
        ASSERT_TRUE(s) << s.error().ToString();
    }
}

// Bones declared out of depth-first order come out in DFS order, parents first, with the
// file-order mapping intact.
TEST(BuildSkeleton, OrdersBonesDepthFirst) {
    const std::string bones =
        Bone("c", "0 1 0", 1, "0 0 0 XYZ", "rx") + Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rx") +
        Bone("d", "1 0 0", 1, "0 0 0 XYZ", "") + Bone("b", "0 1 0", 1, "0 0 0 XYZ", "rx");
    const auto built = testing::Build(Asf(bones, "  root a d\n  a b\n  b c\n"));
    const Skeleton& s = built.skeleton;
    ASSERT_EQ(s.num_bones(), 5);
    const char* expected[] = {"root", "a", "b", "c", "d"};
    for (int i = 0; i < 5; ++i) EXPECT_EQ(s.bone(i).name, expected[i]);
    for (int i = 1; i < 5; ++i) EXPECT_LT(s.parents()[i], i);
    EXPECT_EQ(s.parents()[0], Skeleton::kNoParent);
    EXPECT_EQ(s.parents()[3], 2);                     // c's parent is b
    EXPECT_EQ(s.parents()[4], 0);                     // d's parent is the root
    EXPECT_EQ(s.bone(s.FromFileIndex(1)).name, "c");  // file order: root, c, a, d, b
    EXPECT_EQ(s.bone(s.FromFileIndex(4)).name, "b");
    EXPECT_EQ(s.Find("d"), 4);
    EXPECT_EQ(s.Find("nope"), -1);
}

TEST(BuildSkeleton, ScalesLengthsAndConvertsLimits) {
    const std::string asf =
        ":units\n length 0.45\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n"
        " position 0 10 0\n:bonedata\n begin\n  name a\n  direction 0 2 0\n  length 9\n"
        "  axis 0 0 0 XYZ\n  dof rx tx\n  limits (-90 90)\n   (-1 inf)\n end\n"
        ":hierarchy\n begin\n  root a\n end\n";
    auto raw = acclaim::ParseAsf(asf, "t.asf");
    ASSERT_TRUE(raw) << raw.error().ToString();
    EXPECT_DOUBLE_EQ(raw->DefaultScale(), 0.0254 / 0.45);
    auto s = BuildSkeleton(*raw, raw->DefaultScale());
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->bone(1).length, 9 * 0.0254 / 0.45, 1e-15);
    EXPECT_TRUE(::mocap::testing::VecNear(s->bone(1).direction, math::Vec3::UnitY(), 1e-15));
    EXPECT_TRUE(
        ::mocap::testing::VecNear(s->root_position(), math::Vec3(0, 10 * 0.0254 / 0.45, 0), 1e-15));
    ASSERT_EQ(s->bone(1).limits.size(), 2u);
    EXPECT_NEAR(s->bone(1).limits[0].hi, math::kPi / 2, 1e-15);   // degrees -> radians
    EXPECT_NEAR(s->bone(1).limits[1].lo, -0.0254 / 0.45, 1e-15);  // file units -> metres
    ASSERT_EQ(s->translating_bones().size(), 2u);                 // the root and a
    EXPECT_EQ(s->translating_bones()[1], 1);
}

}  // namespace
}  // namespace mocap::anim

namespace mocap::anim {
namespace {

// Issue #18: numbers at the edges of a double, as a file can write them.
TEST(BuildSkeleton, ADirectionWhoseSizeOverflowsKeepsItsBoneLength) {
    const testing::Built b = testing::Build(
        testing::Asf(testing::Bone("a", "0 1e200 1e200", 2, "0 0 0 XYZ", ""), "  root a\n"));
    const BoneInfo& a = b.skeleton.bone(1);
    EXPECT_DOUBLE_EQ(a.length, 2.0);
    EXPECT_NEAR(a.direction.y(), std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(a.direction.z(), std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(b.skeleton.local_offsets()[1].norm(), 2.0, 1e-12);
}

TEST(BuildSkeleton, TheScaleMustBeWithinItsRange) {
    auto raw = acclaim::ParseAsf(
        testing::Asf(testing::Bone("a", "0 1 0", 1, "0 0 0 XYZ", ""), "  root a\n"), "t.asf");
    ASSERT_TRUE(raw);
    for (double scale : {-0.0, 1e-310, 1e-10, 1e10, 1e308, std::nan("")}) {
        auto s = BuildSkeleton(*raw, scale);
        ASSERT_FALSE(s) << scale;
        EXPECT_EQ(s.error().kind(), core::ErrorKind::kUsage);
    }
    EXPECT_TRUE(BuildSkeleton(*raw, kMinScale));
    EXPECT_TRUE(BuildSkeleton(*raw, kMaxScale / 1e6));
}

TEST(BuildClip, ATranslationTooLargeOnceScaledIsLocatedAtTheValue) {
    const testing::Built b = testing::Build(
        testing::Asf(testing::Bone("a", "0 1 0", 1, "0 0 0 XYZ", "tx l"), "  root a\n"), 0.5);
    for (const auto& [amc, where] : std::vector<std::pair<std::string, std::string>>{
             {"1\nroot 0 1e300 0 0 0 0\na 0 0\n", "test.amc:2:8: root ty is 5e+299 m"},
             {"1\nroot 0 0 0 0 0 0\na 3e6 0\n", "test.amc:3:3: a tx is 1.5e+06 m"},
             {"1\nroot 0 0 0 0 0 0\na 0 0\n2\nroot 0 0 0 0 0 0\na 0 -1e307\n",
              "test.amc:6:5: a l is 5e+306 m"}}) {
        auto motion = acclaim::ParseAmc(amc, "test.amc", b.raw);
        ASSERT_TRUE(motion) << motion.error().ToString();
        auto clip = BuildClip(b.skeleton, *motion);
        ASSERT_FALSE(clip) << amc;
        EXPECT_EQ(clip.error().kind(), core::ErrorKind::kInput);
        EXPECT_EQ(clip.error().ToString().rfind(where, 0), 0u) << clip.error().ToString();
    }
    // 2e6 file units are 1e6 m: the limit itself passes.
    auto motion = acclaim::ParseAmc("1\nroot 2e6 -2e6 0 0 0 0\na 2e6 -2e6\n", "test.amc", b.raw);
    ASSERT_TRUE(motion);
    EXPECT_TRUE(BuildClip(b.skeleton, *motion));
}

}  // namespace
}  // namespace mocap::anim
