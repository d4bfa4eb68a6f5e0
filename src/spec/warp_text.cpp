// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/warp_text.h"

#include <fmt/format.h>

#include "spec/number_text.h"

namespace mocap::spec {
namespace {

core::Error UsageError(std::string message) {
    return core::Error(core::ErrorKind::kUsage, std::move(message));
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
                fmt::format("'{}' is not a key (expected t:s, e.g. 0:0,2:1.5,90f:30f)", key));
        }
        MOCAP_ASSIGN_OR_RETURN(anim::TimeValue t, ParseTimeValue(key.substr(0, colon), "key"));
        MOCAP_ASSIGN_OR_RETURN(anim::TimeValue s, ParseTimeValue(key.substr(colon + 1), "key"));
        step.keys.emplace_back(t, s);
        pos = comma + 1;
    }
    return step;
}

core::Expected<anim::WarpStep> ParseRange(std::string_view text, anim::WarpStep::Kind kind) {
    anim::WarpStep step;
    step.kind = kind;
    const bool loop = kind == anim::WarpStep::Kind::kLoop;
    const char* what = loop ? "loop" : "pingpong";
    step.cycles = loop ? 2 : 1;
    std::string_view range = text;
    if (const std::size_t x = range.rfind('x'); x != std::string_view::npos) {
        if (!ParseInteger(range.substr(x + 1), &step.cycles) || step.cycles < 1) {
            return UsageError(
                fmt::format("{} {}: bad repeat count (expected A:BxN with N >= 1)", what, text));
        }
        range = range.substr(0, x);
    }
    const std::size_t colon = range.find(':');
    if (colon == std::string_view::npos) {
        return UsageError(
            fmt::format("{} {}: expected a source range A:B (seconds, or frames with an f suffix)",
                        what, text));
    }
    MOCAP_ASSIGN_OR_RETURN(step.begin, ParseTimeValue(range.substr(0, colon), what));
    MOCAP_ASSIGN_OR_RETURN(step.end, ParseTimeValue(range.substr(colon + 1), what));
    return step;
}

}  // namespace

core::Expected<anim::TimeValue> ParseTimeValue(std::string_view text, std::string_view what) {
    anim::TimeValue v;
    std::string_view number = text;
    if (!number.empty() && (number.back() == 'f' || number.back() == 'F')) {
        v.in_frames = true;
        number.remove_suffix(1);
    }
    if (!ParseFiniteNumber(number, &v.value)) {
        return UsageError(fmt::format(
            "{} '{}' is not a time (expected seconds such as 1.5, or frames such as 180f)", what,
            text));
    }
    return v;
}

core::Expected<anim::WarpStep> ParseStep(anim::WarpStep::Kind kind, std::string_view text) {
    using Kind = anim::WarpStep::Kind;
    anim::WarpStep step;
    step.kind = kind;
    switch (kind) {
        case Kind::kSpeed:
            if (!ParseFiniteNumber(text, &step.speed)) {
                return UsageError(fmt::format("speed '{}' is not a number", text));
            }
            return step;
        case Kind::kReverse:
            return step;
        case Kind::kResample:
            if (!ParseInteger(text, &step.frames)) {
                return UsageError(fmt::format("resample '{}' is not a frame count", text));
            }
            return step;
        case Kind::kKeys:
            return ParseKeys(text);
        case Kind::kLoop:
        case Kind::kPingPong:
            return ParseRange(text, kind);
    }
    return step;
}

}  // namespace mocap::spec
