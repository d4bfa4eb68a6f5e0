// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/time_map.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mocap::anim {
namespace {

// Tolerance for keys and ranges that touch the ends of the time they map into (seconds).
constexpr double kEdgeTolerance = 1e-9;

core::Error UsageError(std::string message) {
    return core::Error(core::ErrorKind::kUsage, std::move(message));
}

std::string Format(const TimeValue& v) {
    return v.in_frames ? fmt::format("{:g}f", v.value) : fmt::format("{:g}", v.value);
}

}  // namespace

std::string WarpStep::Describe() const {
    switch (kind) {
        case Kind::kSpeed:
            return fmt::format("speed {:g}", speed);
        case Kind::kReverse:
            return "reverse";
        case Kind::kResample:
            return fmt::format("resample {}", frames);
        case Kind::kKeys: {
            std::string s = "keys ";
            for (std::size_t i = 0; i < keys.size(); ++i) {
                s += fmt::format("{}{}:{}", i ? "," : "", Format(keys[i].first),
                                 Format(keys[i].second));
            }
            return s;
        }
        case Kind::kLoop:
            return fmt::format("loop {}:{} x{}", Format(begin), Format(end), cycles);
        case Kind::kPingPong:
            return fmt::format("pingpong {}:{} x{}", Format(begin), Format(end), cycles);
    }
    return "?";
}

core::Expected<void> WarpStep::Validate() const {
    switch (kind) {
        case Kind::kSpeed:
            if (!std::isfinite(speed) || !(std::abs(speed) >= kMinSpeed) ||
                std::abs(speed) > kMaxSpeed) {
                // kMinSpeed and kMaxSpeed, written as a user would.
                return UsageError(fmt::format(
                    "speed {:g} is outside 1e-6..1e6 (expected a non-zero factor; negative "
                    "plays backwards)",
                    speed));
            }
            return {};
        case Kind::kReverse:
            return {};
        case Kind::kResample:
            if (frames < 2) {
                return UsageError(fmt::format(
                    "resample to {} frames is invalid (expected at least 2 frames: the first "
                    "and last frame of the clip)",
                    frames));
            }
            return {};
        case Kind::kKeys: {
            if (keys.size() < 2) {
                return UsageError(
                    fmt::format("keys: {} key{} given (expected at least 2 keys, t0:s0,t1:s1,...)",
                                keys.size(), keys.size() == 1 ? "" : "s"));
            }
            for (std::size_t i = 0; i < keys.size(); ++i) {
                const auto& [tv, sv] = keys[i];
                for (const TimeValue* v : {&tv, &sv}) {
                    if (!std::isfinite(v->value)) {
                        return UsageError(fmt::format(
                            "keys: {} time {} is not a finite number (expected finite times)",
                            v == &tv ? "output" : "source", Format(*v)));
                    }
                }
                const bool negative = tv.value < 0;
                const TimeValue* previous = i > 0 ? &keys[i - 1].first : nullptr;
                const bool not_after = previous && previous->in_frames == tv.in_frames &&
                                       !(tv.value > previous->value);
                if (negative || not_after) {
                    return UsageError(fmt::format(
                        "keys: output time {} is {} (expected times >= 0 and strictly "
                        "increasing)",
                        Format(tv), negative ? "negative" : "not after the previous key"));
                }
            }
            return {};
        }
        case Kind::kLoop:
        case Kind::kPingPong: {
            const char* name = kind == Kind::kLoop ? "loop" : "pingpong";
            if (cycles < 1 || cycles > kMaxCycles) {
                return UsageError(fmt::format(
                    "{} cycles {} is outside 1..{} (expected a whole number of repeats)", name,
                    cycles, kMaxCycles));
            }
            if (!std::isfinite(begin.value) || !std::isfinite(end.value)) {
                return UsageError(fmt::format("{} {}:{} is invalid (expected finite times A < B)",
                                              name, Format(begin), Format(end)));
            }
            if (begin.in_frames == end.in_frames && !(end.value > begin.value)) {
                return UsageError(fmt::format("{} {}:{} is empty (expected A < B)", name,
                                              Format(begin), Format(end)));
            }
            return {};
        }
    }
    return {};
}

double TimeMap::Stage::Apply(double t) const {
    switch (kind) {
        case Kind::kAffine:
            return offset + slope * t;
        case Kind::kKeys: {
            if (t <= keys.front().first) return keys.front().second;
            if (t >= keys.back().first) return keys.back().second;
            const auto it = std::upper_bound(
                keys.begin(), keys.end(), t,
                [](double value, const std::pair<double, double>& k) { return value < k.first; });
            const auto& [t1, s1] = *it;
            const auto& [t0, s0] = *(it - 1);
            const double r = (t - t0) / (t1 - t0);
            return (1.0 - r) * s0 + r * s1;
        }
        case Kind::kLoop: {
            if (t <= 0) return begin;
            if (t >= domain) return begin + length;  // the end of the last cycle
            return begin + std::fmod(t, length);
        }
        case Kind::kPingPong: {
            if (t <= 0) return begin;
            const double phase = std::fmod(t, 2.0 * length);
            return begin + (phase <= length ? phase : 2.0 * length - phase);
        }
        case Kind::kClamp:
            return std::clamp(t, begin, begin + length);
        case Kind::kWrap: {
            if (length <= 0) return begin;
            double u = std::fmod(t - begin, length);
            if (u < 0) u += length;
            return begin + u;
        }
    }
    return t;
}

TimeMap TimeMap::Identity(double source_duration) {
    TimeMap map;
    map.output_duration_ = source_duration;
    map.source_duration_ = source_duration;
    Stage clamp;
    clamp.kind = Stage::Kind::kClamp;
    clamp.length = source_duration;
    map.stages_.push_back(clamp);
    return map;
}

core::Expected<TimeMap> TimeMap::Build(std::span<const WarpStep> steps, double source_duration,
                                       double source_fps, double output_fps, OutsidePolicy outside,
                                       std::optional<double> output_duration) {
    CHECK(source_duration >= 0 && source_fps > 0 && output_fps > 0);
    for (const WarpStep& step : steps) MOCAP_TRY(step.Validate());
    TimeMap map;
    map.source_duration_ = source_duration;
    // Resolve from the clip outward: `inner` is the duration the step's result ranges over.
    std::vector<Stage> reversed;
    double inner = source_duration;
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
        const WarpStep& step = *it;
        Stage stage;
        double covers = inner;  // the step's own input duration
        switch (step.kind) {
            case WarpStep::Kind::kSpeed: {
                stage.slope = step.speed;
                stage.offset = step.speed < 0 ? inner : 0.0;
                covers = inner / std::abs(step.speed);
                break;
            }
            case WarpStep::Kind::kReverse:
                stage.slope = -1.0;
                stage.offset = inner;
                break;
            case WarpStep::Kind::kResample: {
                covers = (step.frames - 1) / output_fps;
                stage.slope = inner / covers;
                break;
            }
            case WarpStep::Kind::kKeys: {
                double previous_t = -1;
                for (const auto& [tv, sv] : step.keys) {
                    const double t = tv.Seconds(output_fps);
                    const double s = sv.Seconds(source_fps);
                    if (t <= previous_t) {  // frames beside seconds; Validate() compared the rest
                        return UsageError(fmt::format(
                            "keys: output time {} is not after the previous key (expected times "
                            ">= 0 and strictly increasing)",
                            Format(tv)));
                    }
                    if (s < -kEdgeTolerance || s > inner + kEdgeTolerance) {
                        return UsageError(
                            fmt::format("keys: source time {} is outside the clip "
                                        "(expected 0 to {:.6g} s)",
                                        Format(sv), inner));
                    }
                    stage.keys.emplace_back(t, std::clamp(s, 0.0, inner));
                    previous_t = t;
                }
                stage.kind = Stage::Kind::kKeys;
                covers = stage.keys.back().first;
                break;
            }
            case WarpStep::Kind::kLoop:
            case WarpStep::Kind::kPingPong: {
                const bool loop = step.kind == WarpStep::Kind::kLoop;
                const char* name = loop ? "loop" : "pingpong";
                const double a = step.begin.Seconds(source_fps);
                const double b = step.end.Seconds(source_fps);
                if (!(a >= -kEdgeTolerance && b <= inner + kEdgeTolerance && b > a)) {
                    return UsageError(
                        fmt::format("{} {}:{} is outside the clip or empty (expected "
                                    "0 <= A < B <= {:.6g} s)",
                                    name, Format(step.begin), Format(step.end), inner));
                }
                stage.kind = loop ? Stage::Kind::kLoop : Stage::Kind::kPingPong;
                stage.begin = std::max(a, 0.0);
                stage.length = std::min(b, inner) - stage.begin;
                covers = step.cycles * stage.length * (loop ? 1.0 : 2.0);
                stage.domain = covers;
                break;
            }
        }
        reversed.push_back(std::move(stage));
        inner = covers;
    }
    map.output_duration_ = output_duration.value_or(inner);
    if (!(map.output_duration_ >= 0) || map.output_duration_ > kMaxOutputSeconds) {
        return UsageError(fmt::format("the output would last {:.6g} s (expected 0 to {:g} s)",
                                      map.output_duration_, kMaxOutputSeconds));
    }
    map.stages_.assign(reversed.rbegin(), reversed.rend());
    Stage policy;
    policy.kind = outside == OutsidePolicy::kLoop ? Stage::Kind::kWrap : Stage::Kind::kClamp;
    policy.length = source_duration;
    map.stages_.push_back(policy);
    return map;
}

double TimeMap::Map(double t) const {
    for (const Stage& stage : stages_) t = stage.Apply(t);
    return t;
}

int TimeMap::FrameCount(double fps) const {
    const double frames = std::floor(output_duration_ * fps + 1e-9 * fps) + 1;
    return static_cast<int>(std::min(frames, 2e9));  // callers bound frame counts far lower
}

TimeMap TimeMap::Then(const TimeMap& next) const {
    TimeMap map;
    map.stages_ = stages_;
    map.stages_.insert(map.stages_.end(), next.stages_.begin(), next.stages_.end());
    map.output_duration_ = output_duration_;
    map.source_duration_ = next.source_duration_;
    return map;
}

}  // namespace mocap::anim
