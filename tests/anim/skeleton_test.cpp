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
