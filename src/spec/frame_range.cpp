// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/frame_range.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "io/contact_sheet_sink.h"
#include "spec/number_text.h"

namespace mocap::spec {
namespace {

bool ParseIndex(std::string_view s, int* out) { return ParseInteger(s, out) && *out >= 0; }

core::Error RangeError(std::string_view text, std::string_view what) {
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("frames '{}': {} (expected A:B with 0 <= A < B, a half-open "
                                   "range of 0-based output frames)",
                                   text, what));
}

}  // namespace

core::Expected<FrameRange> ParseFrameRange(std::string_view text) {
    FrameRange range;
    const auto colon = text.find(':');
    if (colon == std::string_view::npos) {
        if (!ParseIndex(text, &range.begin)) return RangeError(text, "not a frame number");
        range.end = range.begin + 1;
        return range;
    }
    const std::string_view a = text.substr(0, colon);
    const std::string_view b = text.substr(colon + 1);
    if (!a.empty() && !ParseIndex(a, &range.begin)) return RangeError(text, "bad start");
    if (!b.empty() && !ParseIndex(b, &range.end)) return RangeError(text, "bad end");
    if (range.end != FrameRange::kToEnd && range.end <= range.begin) {
        return RangeError(text, "empty range");
    }
    return range;
}

core::Expected<std::pair<int, int>> ParseSheetLayout(std::string_view text) {
    const std::size_t x = text.find_first_of("xX");
    int columns = 0, rows = 0;
    // Integers only (no wrap-around): "4x3"; the bounds below refuse signs.
    if (x == std::string_view::npos || !ParseInteger(text.substr(0, x), &columns) ||
        !ParseInteger(text.substr(x + 1), &rows)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("contact sheet '{}' is not COLSxROWS (e.g. 4x3)", text));
    }
    constexpr int kMax = io::ContactSheetSink::kMaxTilesPerSide;
    if (columns < 1 || rows < 1 || columns > kMax || rows > kMax) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("contact sheet {}x{} is outside 1..{} columns and rows",
                                       columns, rows, kMax));
    }
    return std::make_pair(columns, rows);
}

core::Expected<Chunk> ParseChunk(std::string_view text) {
    const std::size_t slash = text.find('/');
    Chunk chunk;
    if (slash == std::string_view::npos || !ParseInteger(text.substr(0, slash), &chunk.index) ||
        !ParseInteger(text.substr(slash + 1), &chunk.count) || chunk.index < 1 || chunk.count < 1 ||
        chunk.index > chunk.count || chunk.count > kMaxChunks) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("'{}' is not K/N (expected part K of N, 1 <= K <= N <= {})",
                                       text, kMaxChunks));
    }
    return chunk;
}

FrameRange ChunkFrames(const FrameRange& range, int gop, const Chunk& chunk) {
    const std::int64_t frames = range.end - range.begin;
    const std::int64_t groups = (frames + gop - 1) / gop;
    auto start = [&](int k) {  // the first frame of part k (1-based; k = N + 1: the end)
        // Rounded up: with fewer groups than parts, the first parts get them and the last are
        // empty (part 1 always has frames).
        const std::int64_t group = ((k - 1) * groups + chunk.count - 1) / chunk.count;
        return static_cast<int>(range.begin + std::min(frames, group * gop));
    };
    return FrameRange{start(chunk.index), start(chunk.index + 1)};
}

core::Expected<FrameRange> FrameRange::Resolve(int count) const {
    FrameRange r = *this;
    if (r.end == kToEnd) r.end = count;
    if (r.begin < 0 || r.begin >= count || r.end > count) {
        return core::Error(
            core::ErrorKind::kUsage,
            fmt::format("frames {}:{} is outside the output's {} frames (0:{})", begin,
                        end == kToEnd ? std::string() : std::to_string(end), count, count));
    }
    return r;
}

}  // namespace mocap::spec
