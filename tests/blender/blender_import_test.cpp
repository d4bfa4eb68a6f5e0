// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Our BVH in Blender: each ASF/AMC clip written by bvh::BvhWriter (as `convert` writes it) is
// imported by Blender's own BVH importer, headless (tests/blender/joint_heads.py), and every
// bone head Blender poses, at a dozen frames of the clip, is where our forward kinematics puts
// that joint, to 1e-5 m. Skips without a `blender` on the PATH (MOCAP_REQUIRE_BLENDER=1 makes
// that a failure, as CI sets it).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "anim/clip.h"
#include "anim/forward_kinematics.h"
#include "bvh/bvh_writer.h"
#include "test_support.h"

namespace mocap {
namespace {

bool HaveBlender() { return std::system("command -v blender >/dev/null 2>&1") == 0; }

#define MOCAP_REQUIRE_BLENDER()                                                          \
    do {                                                                                 \
        const char* required = std::getenv("MOCAP_REQUIRE_BLENDER");                     \
        if (HaveBlender()) break;                                                        \
        if (required && std::string(required) == "1") {                                  \
            GTEST_FAIL() << "blender not found, and MOCAP_REQUIRE_BLENDER=1 expects it " \
                            "(Debian package blender)";                                  \
        }                                                                                \
        GTEST_SKIP() << "blender not found (Debian package blender; the test needs its " \
                        "BVH importer)";                                                 \
    } while (0)

// Writes the clip as BVH, has Blender import it, and compares every bone head at `frames`.
void ExpectBlenderAgrees(const std::string& asf, const std::string& amc, const std::string& dir) {
    SCOPED_TRACE(amc);
    auto raw = acclaim::ReadAsfFile(asf);
    ASSERT_TRUE(raw) << raw.error().ToString();
    auto skeleton = anim::BuildSkeleton(*raw, raw->DefaultScale());
    ASSERT_TRUE(skeleton) << skeleton.error().ToString();
    auto motion = acclaim::ReadAmcFile(amc, *raw);
    ASSERT_TRUE(motion) << motion.error().ToString();
    auto clip = anim::BuildClip(*skeleton, *motion, 120.0);
    ASSERT_TRUE(clip) << clip.error().ToString();
    const std::string bvh = dir + "/clip.bvh", heads = dir + "/heads.json";
    {
        std::ofstream out(bvh, std::ios::binary);
        bvh::BvhWriter writer(
            *skeleton, clip->num_frames(), 1.0 / clip->fps(),
            [&](std::string_view chunk) { out.write(chunk.data(), chunk.size()); }, "root");
        anim::LocalPose pose(*skeleton);
        for (int f = 0; f < clip->num_frames(); ++f) {
            clip->GetFrame(*skeleton, f, &pose);
            writer.WriteFrame(pose);
        }
    }
    std::string frames;
    const int step = std::max(1, clip->num_frames() / 12);
    for (int f = 0; f < clip->num_frames(); f += step) frames += fmt::format(" {}", f);
    const std::string command = fmt::format(
        "blender -b --factory-startup --python '{}' -- '{}' '{}'{} >'{}/blender.log' 2>&1",
        MOCAP_BLENDER_SCRIPT, bvh, heads, frames, dir);
    ASSERT_EQ(std::system(command.c_str()), 0) << testing::Slurp(dir + "/blender.log");
    const auto json = nlohmann::json::parse(testing::Slurp(heads), nullptr, false);
    ASSERT_FALSE(json.is_discarded()) << testing::Slurp(dir + "/blender.log");
    anim::LocalPose local(*skeleton);
    anim::WorldPose world(*skeleton);
    double worst = 0;
    int compared = 0;
    for (const auto& [frame, pose] : json.at("heads").items()) {
        clip->GetFrame(*skeleton, std::stoi(frame), &local);
        anim::ForwardKinematics(*skeleton, local, &world);
        ASSERT_EQ(static_cast<int>(pose.size()), skeleton->num_bones()) << "frame " << frame;
        for (int b = 0; b < skeleton->num_bones(); ++b) {
            const std::string& name = skeleton->bone(b).name;
            ASSERT_TRUE(pose.contains(name)) << name;
            // A joint is where its bone starts: its parent's end (the root's position).
            const math::Vec3 ours = world.positions[b == 0 ? 0 : skeleton->parents()[b]];
            const auto& h = pose.at(name);
            const math::Vec3 theirs(h.at(0).get<double>(), h.at(1).get<double>(),
                                    h.at(2).get<double>());
            worst = std::max(worst, (ours - theirs).norm());
            ++compared;
        }
    }
    EXPECT_GE(compared, 12 * 30);
    EXPECT_LT(worst, 1e-5) << "Blender " << json.value("version", "?");
    std::printf("Blender %s, %s: %d bone heads, worst %.2g m from ours\n",
                json.value("version", "?").c_str(), amc.c_str(), compared, worst);
}

TEST(Blender, ImportsOurBvhWithTheJointsWhereWePutThem) {
    MOCAP_REQUIRE_BLENDER();
    const std::string dir = testing::ScratchDir("blender_import");
    for (const char* amc : {"throw.amc", "run.amc"}) {
        ExpectBlenderAgrees(testing::DataDir() + "/skeleton.asf", testing::DataDir() + "/" + amc,
                            dir);
    }
    if (const auto shared = testing::ReferenceDir()) {
        for (const char* amc : {"shoot.amc", "punch_kick.amc"}) {
            ExpectBlenderAgrees(*shared + "/skeleton.asf", *shared + "/" + amc, dir);
        }
        ExpectBlenderAgrees(*shared + "/cmu_07/07-walk.asf", *shared + "/cmu_07/07_12-walk.amc",
                            dir);
    }
}

}  // namespace
}  // namespace mocap
