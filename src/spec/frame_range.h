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

}  // namespace mocap::spec
