// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Time warping (DESIGN.md §3). A TimeMap maps output time t (seconds from the first output frame)
// to source time s (seconds into the clip). It is a pure function, so any output frame can be
// computed on its own: frame k of the output at `fps` shows the clip sampled at Map(k / fps).
//
// A map is built from WarpSteps, applied to output time in order: the first step sees output
// time, its result goes to the next, and the last step's result is clip time. Each step covers a
// duration worked out from the steps inside it (a speed of 0.5 over a 2 s clip covers 4 s), so
// the map knows its output duration and frame count. After the last step an outside policy keeps
// s in the clip: clamp to [0, duration] or loop (wrap around it). Maps compose with Then().
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/expected.h"

namespace mocap::anim {

// Bounds a WarpStep must stay within (WarpStep::Validate); settings tables reuse the numbers.
inline constexpr double kMinSpeed = 1e-6;     // smallest |speed| factor
inline constexpr double kMaxSpeed = 1e6;      // largest |speed| factor
inline constexpr int kMaxCycles = 1'000'000;  // most repeats of a loop or pingpong

// A time given on the command line: seconds, or frames (`30f`) at a rate the context names.
struct TimeValue {
    double value = 0.0;
    bool in_frames = false;

    double Seconds(double fps) const { return in_frames ? value / fps : value; }
};

// One warp as the user asked for it (unresolved: durations not yet known).
struct WarpStep {
    enum class Kind {
        kSpeed,     // s = speed * t; speed < 0 plays backwards from the end; |speed| < 1 is slow
        kReverse,   // s = D - t
        kResample,  // exactly `frames` output frames spanning the whole inner duration D:
                    // output frame i maps to i * D / (frames - 1)
        kKeys,      // piecewise linear through (t_i, s_i); holds before the first and after
                    // the last key; non-monotone s allowed (rewinds, holds)
        kLoop,      // repeats [begin, end) `cycles` times
        kPingPong,  // plays [begin, end] forward then backward, `cycles` times
    };
    Kind kind = Kind::kSpeed;
    double speed = 1.0;
    int frames = 0;
    // kKeys: t in output time (frames at the output fps), s in inner time (frames at the source
    // fps). kLoop / kPingPong: `begin`, `end` in inner time.
    std::vector<std::pair<TimeValue, TimeValue>> keys;
    TimeValue begin;
    TimeValue end;
    int cycles = 1;

    std::string Describe() const;  // e.g. "speed 0.5", "resample 600", "loop 1:2 x2"

    // Checks what can be checked without the clip or the frame rates. Fails (kUsage, no
    // location; the message names the quantity, e.g. "speed 0 is outside 1e-6..1e6 (...)") on:
    //  - kSpeed: a speed that is not finite, or with |speed| outside kMinSpeed..kMaxSpeed;
    //  - kResample: fewer than 2 frames;
    //  - kKeys: fewer than 2 keys; a time that is not finite; a negative output time; an output
    //    time not after the previous key's (compared only when both are in the same unit:
    //    seconds and frames need the output rate, which TimeMap::Build checks);
    //  - kLoop / kPingPong: cycles outside 1..kMaxCycles; a time that is not finite; an end
    //    not after the begin (when both are in the same unit).
    // TimeMap::Build calls it first.
    core::Expected<void> Validate() const;
};

enum class OutsidePolicy { kClamp, kLoop };

class TimeMap {
  public:
    // The identity over a clip of `source_duration` seconds.
    static TimeMap Identity(double source_duration);

    // Resolves `steps` (output side first) against a clip of `source_duration` seconds at
    // `source_fps`, for output at `output_fps`. `output_duration` overrides the duration the
    // steps imply (e.g. to loop a clip for 10 s with OutsidePolicy::kLoop). Fails (kUsage) on:
    //  - a step that fails WarpStep::Validate();
    //  - keys whose output times, in seconds, are not strictly increasing;
    //  - a key's source time, or a loop / pingpong range, outside the time it maps into (the
    //    clip, for the last step), or a range that is empty in seconds;
    //  - an output longer than kMaxOutputSeconds.
    static core::Expected<TimeMap> Build(std::span<const WarpStep> steps, double source_duration,
                                         double source_fps, double output_fps,
                                         OutsidePolicy outside = OutsidePolicy::kClamp,
                                         std::optional<double> output_duration = std::nullopt);

    // Source time for output time t (seconds). Always within [0, source_duration()].
    double Map(double t) const;

    // t runs over [0, output_duration()] (seconds).
    double output_duration() const { return output_duration_; }
    double source_duration() const { return source_duration_; }

    // Output frames at `fps`: k / fps for k = 0, 1, ... while k / fps <= output_duration()
    // (1e-9 s tolerance), so a resample to N frames gives exactly N.
    int FrameCount(double fps) const;

    // The map t -> next.Map(this->Map(t)), over this map's output duration.
    TimeMap Then(const TimeMap& next) const;

    static constexpr double kMaxOutputSeconds = 24.0 * 3600.0;

  private:
    struct Stage {
        enum class Kind { kAffine, kKeys, kLoop, kPingPong, kClamp, kWrap };
        Kind kind = Kind::kAffine;
        double offset = 0.0;  // kAffine: u = offset + slope * t
        double slope = 1.0;
        std::vector<std::pair<double, double>> keys;  // kKeys: (t, u), t strictly increasing
        double begin = 0.0;  // kLoop/kPingPong/kClamp/kWrap: the range [begin, begin + length]
        double length = 0.0;
        double domain = 0.0;  // kLoop: the stage's input duration (past it: the range's end)
        double Apply(double t) const;
    };

    std::vector<Stage> stages_;  // applied to t in order
    double output_duration_ = 0.0;
    double source_duration_ = 0.0;
};

}  // namespace mocap::anim
