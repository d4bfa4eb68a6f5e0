// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// idiff-style image comparison on OpenImageIO's ImageBufAlgo::compare. Errors are per channel on
// values scaled to [0, 1] (so 1/255 = 0.0039 is one 8-bit step). A comparison fails when more
// than `fail_percent` of the pixels differ by more than `fail`, or any pixel by more than
// `hard_fail`.
#pragma once

#include <limits>
#include <string>

#include "core/expected.h"

namespace mocap::io {

struct CompareThresholds {
    double fail = 1e-6;         // a pixel "fails" when a channel differs by more than this
    double fail_percent = 0.0;  // allowed percentage of failing pixels
    double hard_fail = std::numeric_limits<double>::infinity();  // no pixel may exceed this
};

struct CompareResult {
    bool same_size = true;
    int width = 0, height = 0;
    double mean_error = 0, rms_error = 0, psnr = 0, max_error = 0;
    int max_x = 0, max_y = 0, max_channel = 0;
    long long failing_pixels = 0;
    double failing_percent = 0;
    bool passed = false;
};

core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& thresholds);

// |a - b| per channel, magnified `gain` times, alpha opaque; written like any output image.
core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain = 4.0f);

}  // namespace mocap::io
