// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/warp_options.h"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <map>

namespace mocap::app {
namespace {

core::Error UsageError(std::string message) {
    return core::Error(core::ErrorKind::kUsage, std::move(message));
}

bool ParseDouble(std::string_view s, double* out) {
    if (s.empty()) return false;
    if (s.front() == '+') s.remove_prefix(1);
    const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

}  // namespace

core::Expected<anim::TimeValue> ParseTimeValue(std::string_view text, std::string_view flag) {
    anim::TimeValue v;
    std::string_view number = text;
    if (!number.empty() && (number.back() == 'f' || number.back() == 'F')) {
        v.in_frames = true;
        number.remove_suffix(1);
    }
    if (!ParseDouble(number, &v.value)) {
        return UsageError(
            fmt::format("{}: '{}' is not a time (expected seconds such as 1.5, or "
                        "frames such as 180f)",
                        flag, text));
    }
    return v;
}

core::Expected<anim::WarpStep> ParseKeys(std::string_view text) {
    anim::WarpStep step;
    step.kind = anim::WarpStep::Kind::kKeys;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        std::size_t comma = text.find(',', pos);
        if (comma == std::string_view::npos) comma = text.size();
        const std::string_view key = text.substr(pos, comma - pos);
        const std::size_t colon = key.find(':');
        if (colon == std::string_view::npos) {
            return UsageError(
                fmt::format("--keys: '{}' is not a key (expected t:s, e.g. "
                            "0:0,2:1.5,90f:30f)",
                            key));
        }
        auto t = ParseTimeValue(key.substr(0, colon), "--keys");
        if (!t) return t.error();
        auto s = ParseTimeValue(key.substr(colon + 1), "--keys");
        if (!s) return s.error();
        step.keys.emplace_back(*t, *s);
        pos = comma + 1;
    }
    return step;
}

core::Expected<anim::WarpStep> ParseRangeStep(std::string_view text, anim::WarpStep::Kind kind) {
    anim::WarpStep step;
    step.kind = kind;
    const bool loop = kind == anim::WarpStep::Kind::kLoop;
    const char* flag = loop ? "--loop" : "--pingpong";
    step.cycles = loop ? 2 : 1;
    std::string_view range = text;
    if (const std::size_t x = range.rfind('x'); x != std::string_view::npos) {
        const std::string_view count = range.substr(x + 1);
        int cycles = 0;
        const auto r = std::from_chars(count.data(), count.data() + count.size(), cycles);
        if (r.ec != std::errc() || r.ptr != count.data() + count.size() || cycles < 1) {
            return UsageError(
                fmt::format("{} {}: bad repeat count (expected A:BxN with N >= 1)", flag, text));
        }
        step.cycles = cycles;
        range = range.substr(0, x);
    }
    const std::size_t colon = range.find(':');
    if (colon == std::string_view::npos) {
        return UsageError(
            fmt::format("{} {}: expected a source range A:B (seconds, or frames "
                        "with an f suffix)",
                        flag, text));
    }
    auto a = ParseTimeValue(range.substr(0, colon), flag);
    if (!a) return a.error();
    auto b = ParseTimeValue(range.substr(colon + 1), flag);
    if (!b) return b.error();
    step.begin = *a;
    step.end = *b;
    return step;
}

void WarpFlags::AddTo(CLI::App* cmd) {
    auto* group = cmd->add_option_group("Time warp (applied in command-line order)");
    group_ = group;
    group->add_option("--speed")
        ->description(
            "Speed factor K: s = K t (0.25 = 4x slower, negative = "
            "backwards)")
        ->type_name("K");
    group->add_flag("--reverse")->description("Play the clip backwards");
    group->add_option("--resample")
        ->description("Exactly N output frames spanning the whole clip")
        ->type_name("N");
    group->add_option("--keys")
        ->description(
            "Piecewise-linear map t0:s0,t1:s1,... (seconds; f suffix = "
            "frames)")
        ->type_name("SPEC");
    group->add_option("--loop")
        ->description("Repeat source range A:B, N times (A:BxN, default 2)")
        ->type_name("A:B[xN]");
    group->add_option("--pingpong")
        ->description("Play source range A:B forward then back, N times")
        ->type_name("A:B[xN]");
    group
        ->add_option("--duration", duration_,
                     "Output length in seconds (default: as the warps "
                     "imply)")
        ->check(CLI::Range(0.0, anim::TimeMap::kMaxOutputSeconds));
    group->add_option("--outside", outside_, "Past the clip's ends: clamp (hold) or loop")
        ->check(CLI::IsMember({"clamp", "loop"}))
        ->capture_default_str();
    group->add_option("--fps", fps_, "Output frame rate (frames per second)")
        ->check(CLI::Range(1e-3, 1e5));
}

core::Expected<WarpOptions> WarpFlags::Collect() const {
    CHECK(group_ != nullptr);  // AddTo() first
    const CLI::App& cmd = *group_;
    WarpOptions options;
    if (cmd.count("--fps")) options.output_fps = fps_;
    if (cmd.count("--duration")) options.duration = duration_;
    options.outside = outside_ == "loop" ? anim::OutsidePolicy::kLoop : anim::OutsidePolicy::kClamp;
    // parse_order() lists each occurrence of each option; results() holds their values in order.
    std::map<const CLI::Option*, std::size_t> used;
    for (const CLI::Option* opt : cmd.parse_order()) {
        const std::string name = opt->get_name();
        const std::size_t index = used[opt]++;
        const auto& results = opt->results();
        const std::string value = index < results.size() ? results[index] : std::string();
        if (name == "--speed") {
            anim::WarpStep step;
            step.kind = anim::WarpStep::Kind::kSpeed;
            if (!ParseDouble(value, &step.speed)) {
                return UsageError(fmt::format("--speed '{}' is not a number", value));
            }
            options.steps.push_back(step);
        } else if (name == "--reverse") {
            anim::WarpStep step;
            step.kind = anim::WarpStep::Kind::kReverse;
            options.steps.push_back(step);
        } else if (name == "--resample") {
            anim::WarpStep step;
            step.kind = anim::WarpStep::Kind::kResample;
            const auto r = std::from_chars(value.data(), value.data() + value.size(), step.frames);
            if (r.ec != std::errc() || r.ptr != value.data() + value.size()) {
                return UsageError(fmt::format("--resample '{}' is not a frame count", value));
            }
            options.steps.push_back(step);
        } else if (name == "--keys") {
            auto step = ParseKeys(value);
            if (!step) return step.error();
            options.steps.push_back(*step);
        } else if (name == "--loop" || name == "--pingpong") {
            auto step = ParseRangeStep(value, name == "--loop" ? anim::WarpStep::Kind::kLoop
                                                               : anim::WarpStep::Kind::kPingPong);
            if (!step) return step.error();
            options.steps.push_back(*step);
        }
    }
    return options;
}

core::Expected<ResolvedWarp> ResolveWarp(const WarpOptions& options, const anim::Clip& clip,
                                         double default_fps) {
    ResolvedWarp warp;
    warp.fps = options.output_fps.value_or(default_fps);
    auto map = anim::TimeMap::Build(options.steps, clip.duration(), clip.fps(), warp.fps,
                                    options.outside, options.duration);
    if (!map) return map.error();
    const double frames = std::floor(map->output_duration() * warp.fps + 1e-9 * warp.fps) + 1;
    if (frames > kMaxOutputFrames) {
        return UsageError(fmt::format("the output would have {:.0f} frames (the limit is {})",
                                      frames, kMaxOutputFrames));
    }
    warp.frames = map->FrameCount(warp.fps);
    warp.map = std::move(*map);
    for (const anim::WarpStep& step : options.steps) {
        if (!warp.description.empty()) warp.description += ", ";
        warp.description += step.Describe();
    }
    if (warp.description.empty()) warp.description = "none";
    return warp;
}

}  // namespace mocap::app
