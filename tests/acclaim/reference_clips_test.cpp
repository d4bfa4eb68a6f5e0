// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Every real CMU file in the reference folder parses, with the frame counts of its MANIFEST.md.
#include <gtest/gtest.h>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "test_support.h"

namespace mocap::acclaim {
namespace {

TEST(ReferenceClips, EveryFileParses) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    struct Clip {
        const char* asf;
        const char* amc;
        int frames;
    };
    const Clip clips[] = {
        {"skeleton.asf", "running.amc", 148},
        {"skeleton.asf", "shoot.amc", 329},
        {"skeleton.asf", "walk.amc", 173},
        {"skeleton.asf", "punch_kick.amc", 450},
        {"cmu_07/07-walk.asf", "cmu_07/07_12-walk.amc", 245},
    };
    for (const Clip& c : clips) {
        auto skeleton = ReadAsfFile(dir + "/" + c.asf);
        ASSERT_TRUE(skeleton) << skeleton.error().ToString();
        EXPECT_EQ(skeleton->bones.size(), 30u) << c.asf;
        EXPECT_DOUBLE_EQ(skeleton->length_unit, 0.45);
        auto motion = ReadAmcFile(dir + "/" + c.amc, *skeleton);
        ASSERT_TRUE(motion) << motion.error().ToString();
        EXPECT_EQ(motion->num_frames, c.frames) << c.amc;
        EXPECT_EQ(motion->first_frame_number, 1) << c.amc;
    }
}

}  // namespace
}  // namespace mocap::acclaim
