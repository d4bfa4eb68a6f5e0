// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Time warps on every real CMU reference clip: the identity and same-count resample reproduce the
// clip, resampling gives exact frame counts with the clip's ends, N -> 2N -> N round-trips, and a
// warped motion written as AMC reads back to the same joint positions with no Euler flips.
#include <gtest/gtest.h>

#include "acclaim/amc_parser.h"
#include "acclaim/amc_writer.h"
#include "anim/euler_export.h"
#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "anim/time_map.h"
#include "anim_test_util.h"
#include "test_support.h"

namespace mocap::anim {
namespace {

using testing::Loaded;

// World joint positions of output frame k of `map` at `fps`.
std::vector<math::Vec3> WarpedPositions(const Loaded& c, const TimeMap& map, double fps, int k) {
    LocalPose local(c.skeleton);
    WorldPose world(c.skeleton);
    SampleClip(c.skeleton, c.clip, map.Map(k / fps), &local);
    ForwardKinematics(c.skeleton, local, &world);
    return world.positions;
}

std::vector<math::Vec3> FramePositions(const Skeleton& skeleton, const Clip& clip, int f) {
    LocalPose local(skeleton);
    WorldPose world(skeleton);
    clip.GetFrame(skeleton, f, &local);
    ForwardKinematics(skeleton, local, &world);
    return world.positions;
}

double MaxDistance(const std::vector<math::Vec3>& a, const std::vector<math::Vec3>& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
    return d;
}

WarpStep Step(WarpStep::Kind kind, double speed = 1, int frames = 0) {
    WarpStep s;
    s.kind = kind;
    s.speed = speed;
    s.frames = frames;
    return s;
}

TimeMap BuildMap(const Loaded& c, std::vector<WarpStep> steps, double fps) {
    auto map = TimeMap::Build(steps, c.clip.duration(), c.clip.fps(), fps);
    EXPECT_TRUE(map) << map.error().ToString();
    return std::move(*map);
}

// The warped motion as a RawMotion, as `warp` writes it.
RawMotion Export(const Loaded& c, const TimeMap& map, double fps) {
    EulerExporter exporter(c.skeleton, c.motion.layout, c.motion.angles_in_degrees);
    LocalPose pose(c.skeleton);
    for (int k = 0; k < map.FrameCount(fps); ++k) {
        const double s = map.Map(k / fps);
        SampleClip(c.skeleton, c.clip, s, &pose);
        const int nearest = static_cast<int>(std::lround(s * c.clip.fps()));
        exporter.Append(pose, k == 0 ? c.motion.frame(nearest) : std::span<const double>());
    }
    RawMotion m = exporter.Take(1);
    m.header = c.motion.header;
    m.bone_order = c.motion.bone_order;
    return m;
}

TEST(WarpReference, IdentityReproducesEveryFrame) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const Loaded& c : testing::LoadReferenceClips(dir)) {
        const TimeMap identity = BuildMap(c, {}, c.clip.fps());
        ASSERT_EQ(identity.FrameCount(c.clip.fps()), c.clip.num_frames()) << c.name;
        double worst = 0;
        for (int f = 0; f < c.clip.num_frames(); ++f) {
            worst = std::max(worst, MaxDistance(WarpedPositions(c, identity, c.clip.fps(), f),
                                                FramePositions(c.skeleton, c.clip, f)));
        }
        EXPECT_LE(worst, 1e-12) << c.name;
        // A resample to the clip's own frame count is the identity too.
        const TimeMap same =
            BuildMap(c, {Step(WarpStep::Kind::kResample, 1, c.clip.num_frames())}, c.clip.fps());
        worst = 0;
        for (int f = 0; f < c.clip.num_frames(); ++f) {
            worst = std::max(worst, MaxDistance(WarpedPositions(c, same, c.clip.fps(), f),
                                                FramePositions(c.skeleton, c.clip, f)));
        }
        EXPECT_LE(worst, 1e-12) << c.name;
    }
}

TEST(WarpReference, ResampleHasNFramesWithTheClipsEnds) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const Loaded& c : testing::LoadReferenceClips(dir)) {
        for (int n : {2, 100, 600, 2000}) {
            for (double fps : {120.0, 30.0}) {
                const TimeMap map = BuildMap(c, {Step(WarpStep::Kind::kResample, 1, n)}, fps);
                ASSERT_EQ(map.FrameCount(fps), n);
                EXPECT_LE(MaxDistance(WarpedPositions(c, map, fps, 0),
                                      FramePositions(c.skeleton, c.clip, 0)),
                          1e-12);
                EXPECT_LE(MaxDistance(WarpedPositions(c, map, fps, n - 1),
                                      FramePositions(c.skeleton, c.clip, c.clip.num_frames() - 1)),
                          1e-12);
            }
        }
    }
}

// Resamples the clip to `up` frames (written out as AMC values and read back as a clip, as
// `warp` would), then back to its own N frames; returns the worst joint error over all frames
// relative to the largest joint move between two adjacent source frames.
double UpThenDownError(const Loaded& c, int up) {
    const int n = c.clip.num_frames();
    const double fps = c.clip.fps();
    const RawMotion upsampled =
        Export(c, BuildMap(c, {Step(WarpStep::Kind::kResample, 1, up)}, fps), fps);
    auto up_clip = BuildClip(c.skeleton, upsampled, fps);
    EXPECT_TRUE(up_clip);
    EXPECT_EQ(up_clip->num_frames(), up);
    auto back_map = TimeMap::Build(std::vector<WarpStep>{Step(WarpStep::Kind::kResample, 1, n)},
                                   up_clip->duration(), fps, fps);
    EXPECT_TRUE(back_map);
    EXPECT_EQ(back_map->FrameCount(fps), n);
    LocalPose local(c.skeleton);
    WorldPose world(c.skeleton);
    double worst = 0;
    double largest_step = 0;
    for (int f = 0; f < n; ++f) {
        SampleClip(c.skeleton, *up_clip, back_map->Map(f / fps), &local);
        ForwardKinematics(c.skeleton, local, &world);
        worst =
            std::max(worst, MaxDistance(world.positions, FramePositions(c.skeleton, c.clip, f)));
        if (f > 0) {
            largest_step =
                std::max(largest_step, MaxDistance(FramePositions(c.skeleton, c.clip, f),
                                                   FramePositions(c.skeleton, c.clip, f - 1)));
        }
    }
    std::printf("%s: N -> %d -> N worst joint error %.3g m (%.3g of the largest frame step)\n",
                c.name.c_str(), up, worst, worst / largest_step);
    return worst / largest_step;
}

// N -> 2N-1 -> N: every other upsampled frame lands on a source frame, so the round trip is exact
// (up to the AMC's 1e-10 degree rounding). N -> 2N -> N: the upsampled frames fall between
// source frames, and interpolating between interpolated poses cuts corners a little; measured
// on the reference clips: 0.013 to 0.073 of the largest frame-to-frame joint move, and 0.25 on
// shoot.amc, whose left thumb turns 180 degrees in one frame. An off-by-one frame mapping
// (i M / N, or N + 1 frames) would give about 1.
TEST(WarpReference, UpThenDownRoundTrips) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const Loaded& c : testing::LoadReferenceClips(dir)) {
        EXPECT_LT(UpThenDownError(c, 2 * c.clip.num_frames() - 1), 1e-9) << c.name;
        EXPECT_LT(UpThenDownError(c, 2 * c.clip.num_frames()), 0.3) << c.name;
    }
}

// warp -> write AMC -> parse -> FK equals the in-memory warped FK (1e-6 m), and no channel jumps
// by more than kMaxJump between adjacent output frames at speeds up to real time (a flip or a
// 360-degree wrap would jump by 180 or 360 degrees) -- unless the source itself jumps further
// (shoot.amc's lthumb turns 180 degrees between frames 232 and 233); never beyond the source.
double LargestRotationJump(const Skeleton& skeleton, const RawMotion& m) {
    double largest = 0;
    for (int k = 1; k < m.num_frames; ++k) {
        const auto a = m.frame(k - 1);
        const auto b = m.frame(k);
        for (int bone = 0; bone < skeleton.num_bones(); ++bone) {
            const BoneInfo& info = skeleton.bone(bone);
            const int offset = m.layout.offsets[info.file_index];
            for (std::size_t ch = 0; ch < info.dofs.size(); ++ch) {
                if (!IsRotation(info.dofs[ch])) continue;
                largest = std::max(largest, std::abs(b[offset + ch] - a[offset + ch]));
            }
        }
    }
    return largest;
}

TEST(WarpReference, AmcExportRoundTripsWithoutEulerFlips) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    constexpr double kMaxJump = 45.0;  // degrees per output frame
    for (const Loaded& c : testing::LoadReferenceClips(dir)) {
        const double allowed_jump = std::max(kMaxJump, LargestRotationJump(c.skeleton, c.motion));
        const double fps = c.clip.fps();
        WarpStep keys;
        keys.kind = WarpStep::Kind::kKeys;
        const double d = c.clip.duration();
        keys.keys = {{{0, false}, {0, false}},
                     {{d, false}, {d, false}},
                     {{1.5 * d, false}, {0.5 * d, false}}};  // forward, then rewind halfway
        const std::vector<std::vector<WarpStep>> warps = {
            {Step(WarpStep::Kind::kSpeed, 0.37)},
            {Step(WarpStep::Kind::kResample, 1, 2 * c.clip.num_frames() + 7)},
            {Step(WarpStep::Kind::kReverse)},
            {keys},
        };
        for (const auto& steps : warps) {
            const TimeMap map = BuildMap(c, steps, fps);
            const RawMotion exported = Export(c, map, fps);
            std::string text;
            acclaim::WriteAmc(c.raw, exported, {},
                              [&](std::string_view chunk) { text.append(chunk); });
            auto parsed = acclaim::ParseAmc(text, "warped.amc", c.raw);
            ASSERT_TRUE(parsed) << parsed.error().ToString();
            ASSERT_EQ(parsed->num_frames, map.FrameCount(fps));
            auto reread = BuildClip(c.skeleton, *parsed, fps);
            ASSERT_TRUE(reread);
            double worst = 0;
            for (int k = 0; k < parsed->num_frames; ++k) {
                worst = std::max(worst, MaxDistance(WarpedPositions(c, map, fps, k),
                                                    FramePositions(c.skeleton, *reread, k)));
            }
            EXPECT_LE(worst, 1e-6) << c.name << " " << steps[0].Describe();
            EXPECT_LE(LargestRotationJump(c.skeleton, *parsed), allowed_jump + 1e-6)
                << c.name << " " << steps[0].Describe();
        }
    }
}

// A bone with two rotation dofs stays within them when sampled between frames.
TEST(WarpReference, TwoDofBonesStayInTheirDofs) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const Loaded c = testing::LoadFiles(dir + "/skeleton.asf", dir + "/shoot.amc");
    const int foot = c.skeleton.Find("lfoot");  // dof rx rz
    ASSERT_GE(foot, 0);
    LocalPose pose(c.skeleton);
    double worst_y = 0;
    for (int f = 0; f + 1 < c.clip.num_frames(); ++f) {
        SampleClip(c.skeleton, c.clip, (f + 0.5) / c.clip.fps(), &pose);
        const math::Vec3 angles =
            math::QuaternionToEuler(pose.rotations[foot], c.skeleton.bone(foot).order);
        worst_y = std::max(worst_y, std::abs(angles.y()));
    }
    EXPECT_LT(worst_y, 1e-12);
}

}  // namespace
}  // namespace mocap::anim
