// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Frame ranges on the command line, `A:B`, are half-open: frames A <= f < B, 0-based, like every
// frame range in this tool. `A:` runs to the end, `:B` starts at 0, and a single `K` means K:K+1.
#pragma once

#include <string_view>
#include <utility>

#include "core/expected.h"

namespace mocap::spec {

struct FrameRange {
    static constexpr int kToEnd = -1;
    int begin = 0;
    int end = kToEnd;  // exclusive; kToEnd = the last frame + 1

    // The range clipped to [0, count); fails if it selects frames beyond `count`.
    core::Expected<FrameRange> Resolve(int count) const;
};

core::Expected<FrameRange> ParseFrameRange(std::string_view text);

// A contact sheet's layout, `COLSxROWS` (e.g. "4x3"): {columns, rows}. Fails (kUsage) on any
// other text; the counts themselves are checked by the sheet.
core::Expected<std::pair<int, int>> ParseSheetLayout(std::string_view text);

// Part K of N of a render (`--chunk K/N`), 1-based: 1 <= index <= count.
struct Chunk {
    int index = 1;
    int count = 1;
};

// Most parts a render is split into.
inline constexpr int kMaxChunks = 100000;

// "K/N" with 1 <= K <= N <= kMaxChunks; fails (kUsage) on any other text.
core::Expected<Chunk> ParseChunk(std::string_view text);

// The frames of part `chunk` of `range` (resolved), cut on GOP boundaries: `range` is split into
// whole groups of `gop` frames counted from range.begin (the last may be shorter), and the part
// gets groups [ceil((K-1) G / N), ceil(K G / N)) of the G groups, so the N parts are disjoint,
// in order, cover `range` and start with key frames where a single render has them. When N > G
// the last parts are empty (begin == end); part 1 never is.
FrameRange ChunkFrames(const FrameRange& range, int gop, const Chunk& chunk);

}  // namespace mocap::spec
