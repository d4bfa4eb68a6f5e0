// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/time_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_support.h"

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

// One block per way a step is wrong on its own: the message names the quantity and the value,
// and no command-line flag (the same steps come from scene files).
TEST(WarpStep, Validate) {
    auto fails = [](const WarpStep& step, const std::string& fragment) {
        ::mocap::testing::ExpectDomainError(step.Validate(), fragment);
    };
    auto frames = [](double v) { return TimeValue{v, true}; };
    auto seconds = [](double v) { return TimeValue{v, false}; };
    { fails(Speed(0), "speed 0 is outside 1e-6..1e6 (expected a non-zero factor"); }
    { fails(Speed(std::nan("")), "speed nan is outside"); }
    { fails(Speed(std::numeric_limits<double>::infinity()), "speed inf is outside"); }
    { fails(Speed(kMaxSpeed * 2), "speed 2e+06 is outside"); }
    { fails(Speed(-kMinSpeed / 2), "speed -5e-07 is outside"); }
    { fails(Resample(1), "resample to 1 frames is invalid (expected at least 2 frames"); }
    { fails(Resample(-5), "resample to -5 frames"); }
    { fails(Keys({}), "keys: 0 keys given (expected at least 2 keys"); }
    { fails(Keys({{0, 0}}), "keys: 1 key given"); }
    { fails(Keys({{0, 0}, {std::nan(""), 1}}), "keys: output time nan is not a finite number"); }
    { fails(Keys({{0, 0}, {1, HUGE_VAL}}), "keys: source time inf is not a finite number"); }
    { fails(Keys({{-1, 0}, {1, 1}}), "keys: output time -1 is negative"); }
    { fails(Keys({{0, 0}, {0, 1}}), "keys: output time 0 is not after the previous key"); }
    { fails(Keys({{0, 0}, {2, 1}, {1, 2}}), "output time 1 is not after the previous key"); }
    {
        WarpStep step = Keys({});
        step.keys = {{frames(0), seconds(0)}, {frames(-3), seconds(1)}};
        fails(step, "keys: output time -3f is negative");
    }
    { fails(Range(Kind::kLoop, 0, 1, 0), "loop cycles 0 is outside 1..1000000"); }
    { fails(Range(Kind::kPingPong, 0, 1, kMaxCycles + 1), "pingpong cycles 1000001 is outside"); }
    { fails(Range(Kind::kLoop, 2, 1, 1), "loop 2:1 is empty (expected A < B)"); }
    { fails(Range(Kind::kPingPong, 1, 1, 1), "pingpong 1:1 is empty"); }
    { fails(Range(Kind::kLoop, 0, std::nan(""), 1), "loop 0:nan is invalid (expected finite"); }
    {
        WarpStep step = Range(Kind::kLoop, 0, 0, 1);
        step.begin = frames(30);
        step.end = frames(10);
        fails(step, "loop 30f:10f is empty");
    }
    // Valid: the bounds themselves, and what only Build can judge (mixed units, the clip).
    EXPECT_TRUE(Speed(kMinSpeed).Validate());
    EXPECT_TRUE(Speed(-kMaxSpeed).Validate());
    EXPECT_TRUE(Resample(2).Validate());
    EXPECT_TRUE(Reverse().Validate());
    EXPECT_TRUE(Range(Kind::kLoop, 0, 99, kMaxCycles).Validate());
    {
        WarpStep step = Keys({});
        step.keys = {{seconds(1), seconds(0)}, {frames(10), seconds(1)}};
        EXPECT_TRUE(step.Validate());
        WarpStep range = Range(Kind::kLoop, 0, 0, 1);
        range.begin = seconds(1);
        range.end = frames(10);
        EXPECT_TRUE(range.Validate());
    }
}

// What needs the clip and the rates: Build's own checks, after each step's Validate().
TEST(TimeMap, Validity) {
    auto fails = [](std::vector<WarpStep> steps, const std::string& fragment) {
        auto map = TimeMap::Build(steps, 2.0, 120.0, 30.0);
        ASSERT_FALSE(map) << fragment;
        EXPECT_EQ(map.error().kind(), core::ErrorKind::kUsage);
        const std::string& message = map.error().message();
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
        EXPECT_EQ(message.find("--"), std::string::npos) << message;
    };
    { fails({Speed(0)}, "speed 0 is outside 1e-6..1e6"); }
    { fails({Speed(std::nan(""))}, "is outside"); }
    { fails({Speed(1e9)}, "is outside"); }
    { fails({Resample(0)}, "resample to 0 frames is invalid"); }
    { fails({Resample(1)}, "at least 2 frames"); }
    { fails({Keys({{0, 0}})}, "at least 2 keys"); }
    { fails({Keys({{0, 0}, {2, 1}, {1, 2}})}, "strictly increasing"); }
    { fails({Keys({{0, 0}, {0, 1}})}, "strictly increasing"); }
    { fails({Keys({{-1, 0}, {1, 1}})}, "negative"); }
    {
        fails({Keys({{0, 0}, {1, 2.5}})},
              "keys: source time 2.5 is outside the clip (expected 0 to 2 s)");
    }
    {
        // 1 s then frame 30 at 30 fps (also 1 s): only comparable once the rate is known.
        WarpStep step = Keys({});
        step.keys = {{TimeValue{1, false}, TimeValue{0, false}},
                     {TimeValue{30, true}, TimeValue{1, false}}};
        fails({step}, "keys: output time 30f is not after the previous key");
    }
    {
        fails({Range(Kind::kLoop, 1.5, 2.5, 2)},
              "loop 1.5:2.5 is outside the clip or empty (expected 0 <= A < B <= 2 s)");
    }
    { fails({Range(Kind::kLoop, 1.0, 1.0, 2)}, "loop 1:1 is empty"); }
    {
        // 1 s to source frame 60 at 120 fps (0.5 s): empty only in seconds.
        WarpStep step = Range(Kind::kPingPong, 1.0, 0, 1);
        step.end = TimeValue{60, true};
        fails({step}, "pingpong 1:60f is outside the clip or empty");
    }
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
