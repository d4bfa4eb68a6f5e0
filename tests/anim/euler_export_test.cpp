// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/euler_export.h"

#include <gtest/gtest.h>

#include "anim_test_util.h"

namespace mocap::anim {
namespace {

// A pose exported and rebuilt is the same pose; angles follow the previous frame across 180
// degrees instead of wrapping to -180.
TEST(EulerExporter, FollowsThePreviousFrameAcross180Degrees) {
    const auto b =
        testing::Build(testing::Asf(testing::Bone("a", "0 1 0", 1, "0 0 0 XYZ", "rx ry rz") +
                                        testing::Bone("c", "1 0 0", 1, "0 0 0 ZYX", "rz"),
                                    "  root a\n  a c\n"));
    const Clip clip = testing::BuildAmc(b,
                                        "1\nroot 1 2 3 0 0 170\na 10 20 175\nc 178\n"
                                        "2\nroot 2 2 3 0 0 185\na 10 20 185\nc 190\n"
                                        "3\nroot 3 2 3 0 0 200\na 10 20 195\nc 200\n");
    EulerExporter exporter(b.skeleton, ChannelLayout::Of(b.raw), /*degrees=*/true);
    LocalPose pose(b.skeleton);
    for (int f = 0; f < 3; ++f) {
        clip.GetFrame(b.skeleton, f, &pose);
        exporter.Append(pose);
    }
    const RawMotion m = exporter.Take(1);
    ASSERT_EQ(m.num_frames, 3);
    // Root: TX TY TZ RX RY RZ; then a: rx ry rz; then c: rz.
    const double expected[3][10] = {{1, 2, 3, 0, 0, 170, 10, 20, 175, 178},
                                    {2, 2, 3, 0, 0, 185, 10, 20, 185, 190},
                                    {3, 2, 3, 0, 0, 200, 10, 20, 195, 200}};
    for (int f = 0; f < 3; ++f) {
        for (int i = 0; i < 10; ++i) {
            EXPECT_NEAR(m.frame(f)[i], expected[f][i], 1e-9) << "frame " << f << " value " << i;
        }
    }
}

}  // namespace
}  // namespace mocap::anim
