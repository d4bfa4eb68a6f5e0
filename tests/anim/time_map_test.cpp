// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/time_map.h"

#include <gtest/gtest.h>

#include <random>

namespace mocap::anim {
namespace {

using Kind = WarpStep::Kind;

WarpStep Speed(double k) {
    WarpStep s;
    s.kind = Kind::kSpeed;
    s.speed = k;
    return s;
}
WarpStep Reverse() {
    WarpStep s;
    s.kind = Kind::kReverse;
    return s;
}
WarpStep Resample(int n) {
    WarpStep s;
    s.kind = Kind::kResample;
    s.frames = n;
    return s;
}
WarpStep Keys(std::vector<std::pair<double, double>> keys) {
    WarpStep s;
    s.kind = Kind::kKeys;
    for (auto [t, v] : keys) s.keys.push_back({TimeValue{t, false}, TimeValue{v, false}});
    return s;
}
WarpStep Range(Kind kind, double a, double b, int cycles) {
    WarpStep s;
    s.kind = kind;
    s.begin = {a, false};
    s.end = {b, false};
    s.cycles = cycles;
    return s;
}

TimeMap Build(std::vector<WarpStep> steps, double duration = 2.0, double fps = 120.0,
              OutsidePolicy outside = OutsidePolicy::kClamp,
              std::optional<double> output_duration = std::nullopt) {
    auto map = TimeMap::Build(steps, duration, 120.0, fps, outside, output_duration);
    EXPECT_TRUE(map) << map.error().ToString();
    return std::move(*map);
}

TEST(TimeMap, Validity) {
    auto fails = [](std::vector<WarpStep> steps, const std::string& fragment) {
        auto map = TimeMap::Build(steps, 2.0, 120.0, 30.0);
        ASSERT_FALSE(map) << fragment;
        EXPECT_EQ(map.error().kind(), core::ErrorKind::kUsage);
        EXPECT_NE(map.error().message().find(fragment), std::string::npos) << map.error().message();
    };
    { fails({Speed(0)}, "--speed 0 is invalid"); }
    { fails({Speed(std::nan(""))}, "is invalid"); }
    { fails({Speed(1e9)}, "is invalid"); }
    { fails({Resample(0)}, "--resample 0 is invalid"); }
    { fails({Resample(1)}, "at least 2 frames"); }
    { fails({Keys({{0, 0}})}, "at least 2 keys"); }
    { fails({Keys({{0, 0}, {2, 1}, {1, 2}})}, "strictly increasing"); }
    { fails({Keys({{0, 0}, {0, 1}})}, "strictly increasing"); }
    { fails({Keys({{-1, 0}, {1, 1}})}, "negative"); }
    { fails({Keys({{0, 0}, {1, 2.5}})}, "outside the clip"); }
    { fails({Range(Kind::kLoop, 1.5, 2.5, 2)}, "outside the clip or empty"); }
    { fails({Range(Kind::kLoop, 1.0, 1.0, 2)}, "outside the clip or empty"); }
    { fails({Range(Kind::kPingPong, 0.0, 1.0, 0)}, "cycles"); }
    { fails({Speed(1e-6 * 1.01), Speed(1e-6 * 1.01)}, "the output would last"); }
}

TEST(TimeMap, IdentityCoversTheClipFrameForFrame) {
    const TimeMap map = Build({});
    EXPECT_DOUBLE_EQ(map.output_duration(), 2.0);
    EXPECT_EQ(map.FrameCount(120.0), 241);
    for (double t : {0.0, 0.3, 1.999, 2.0}) EXPECT_DOUBLE_EQ(map.Map(t), t);
    EXPECT_DOUBLE_EQ(map.Map(5.0), 2.0);  // clamped
    EXPECT_DOUBLE_EQ(map.Map(-1.0), 0.0);
}

TEST(TimeMap, SpeedScalesAndNegativeSpeedPlaysFromTheEnd) {
    const TimeMap slow = Build({Speed(0.25)});
    EXPECT_DOUBLE_EQ(slow.output_duration(), 8.0);
    EXPECT_DOUBLE_EQ(slow.Map(4.0), 1.0);
    const TimeMap back = Build({Speed(-2)});
    EXPECT_DOUBLE_EQ(back.output_duration(), 1.0);
    EXPECT_DOUBLE_EQ(back.Map(0.0), 2.0);
    EXPECT_DOUBLE_EQ(back.Map(0.25), 1.5);
    EXPECT_DOUBLE_EQ(back.Map(1.0), 0.0);
}

TEST(TimeMap, ReverseTwiceIsTheIdentity) {
    const TimeMap once = Build({Reverse()});
    const TimeMap twice = Build({Reverse(), Reverse()});
    for (double t = 0; t <= 2.0; t += 0.01) {
        EXPECT_DOUBLE_EQ(once.Map(t), 2.0 - t);
        EXPECT_NEAR(twice.Map(t), t, 1e-15);
    }
}

// The classic "new frame count" warp: exactly N frames, first and last on the clip's ends, frame
// i on source frame i (M-1)/(N-1) -- not i M / N, and not N + 1 frames.
TEST(TimeMap, ResampleGivesExactlyNFramesSpanningTheClip) {
    const int source_frames = 329;
    const double duration = (source_frames - 1) / 120.0;
    for (int n : {2, 3, 100, 329, 550, 600, 1000, 2000}) {
        for (double fps : {120.0, 30.0, 29.97, 24.0}) {
            const TimeMap map = Build({Resample(n)}, duration, fps);
            ASSERT_EQ(map.FrameCount(fps), n) << n << " at " << fps;
            EXPECT_DOUBLE_EQ(map.Map(0.0), 0.0);
            EXPECT_NEAR(map.Map((n - 1) / fps), duration, 1e-12);
            for (int i : {1, n / 3, n - 2}) {
                const double source_frame = map.Map(i / fps) * 120.0;
                EXPECT_NEAR(source_frame, i * (source_frames - 1.0) / (n - 1), 1e-9);
            }
        }
    }
}

TEST(TimeMap, KeysHoldAndRewind) {
    const TimeMap map = Build({Keys({{0, 0}, {1, 1}, {2, 1}, {3, 0.5}})});
    EXPECT_DOUBLE_EQ(map.output_duration(), 3.0);
    EXPECT_DOUBLE_EQ(map.Map(0.5), 0.5);
    EXPECT_DOUBLE_EQ(map.Map(1.5), 1.0);   // hold
    EXPECT_DOUBLE_EQ(map.Map(2.5), 0.75);  // rewind
    EXPECT_DOUBLE_EQ(map.Map(4.0), 0.5);   // after the last key
}

TEST(TimeMap, LoopAndPingPong) {
    const TimeMap loop = Build({Range(Kind::kLoop, 0.5, 1.0, 3)});
    EXPECT_DOUBLE_EQ(loop.output_duration(), 1.5);
    EXPECT_DOUBLE_EQ(loop.Map(0.25), 0.75);
    EXPECT_DOUBLE_EQ(loop.Map(0.5), 0.5);  // the second cycle starts
    EXPECT_DOUBLE_EQ(loop.Map(1.5), 1.0);  // the last frame ends the last cycle
    const TimeMap ping = Build({Range(Kind::kPingPong, 0.0, 1.0, 2)});
    EXPECT_DOUBLE_EQ(ping.output_duration(), 4.0);
    EXPECT_DOUBLE_EQ(ping.Map(0.5), 0.5);
    EXPECT_DOUBLE_EQ(ping.Map(1.5), 0.5);
    EXPECT_DOUBLE_EQ(ping.Map(2.25), 0.25);
    EXPECT_DOUBLE_EQ(ping.Map(4.0), 0.0);
}

TEST(TimeMap, OutsidePolicyLoopWrapsPastTheEnd) {
    const TimeMap map = Build({}, 1.0, 120.0, OutsidePolicy::kLoop, 3.0);
    EXPECT_DOUBLE_EQ(map.output_duration(), 3.0);
    EXPECT_NEAR(map.Map(1.25), 0.25, 1e-15);
    EXPECT_NEAR(map.Map(2.5), 0.5, 1e-15);
    const TimeMap clamp = Build({}, 1.0, 120.0, OutsidePolicy::kClamp, 3.0);
    EXPECT_DOUBLE_EQ(clamp.Map(2.5), 1.0);
}

// Building steps together equals composing the maps of each step, and Then() composes functions.
TEST(TimeMap, CompositionIsFunctionComposition) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> t_dist(-0.5, 5.0);
    const TimeMap outer = Build({Speed(0.5)}, 2.0);  // t in [0, 4] -> [0, 2]
    const TimeMap inner = Build({Reverse()}, 2.0);   // [0, 2] -> [0, 2]
    const TimeMap both = Build({Speed(0.5), Reverse()}, 2.0);
    const TimeMap composed = outer.Then(inner);
    EXPECT_DOUBLE_EQ(composed.output_duration(), both.output_duration());
    for (int i = 0; i < 1000; ++i) {
        const double t = t_dist(rng);
        EXPECT_DOUBLE_EQ(composed.Map(t), inner.Map(outer.Map(t)));
        EXPECT_NEAR(both.Map(t), composed.Map(t), 1e-15);
    }
}

}  // namespace
}  // namespace mocap::anim
