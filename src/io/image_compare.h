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
#include "core/image.h"

namespace mocap::io {

struct CompareThresholds {
    double fail = 1e-6;         // a pixel "fails" when a channel differs by more than this
    double fail_percent = 0.0;  // allowed percentage of failing pixels
    double hard_fail = std::numeric_limits<double>::infinity();  // no pixel may exceed this
    // The same three for a warning (idiff's -warn, -warnpercent, -hardwarn): a comparison that
    // passes the fail thresholds but not these warns.
    double warn = 1e-6;
    double warn_percent = 0.0;
    double hard_warn = std::numeric_limits<double>::infinity();
};

struct CompareResult {
    bool same_size = true;
    int width = 0, height = 0;
    double mean_error = 0, rms_error = 0, psnr = 0, max_error = 0;
    int max_x = 0, max_y = 0, max_channel = 0;
    long long failing_pixels = 0, warning_pixels = 0;  // over `fail`, over `warn`
    double failing_percent = 0, warning_percent = 0;
    bool passed = false;  // within the fail thresholds
    bool warned = false;  // beyond the warn thresholds
};

core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& thresholds);

// CompareImageFiles on two RGBA8 pictures in memory (a video's decoded frames).
core::Expected<CompareResult> ComparePixels(const core::ImageView& a, const core::ImageView& b,
                                            const CompareThresholds& thresholds);

// |a - b| per channel, magnified `gain` times, alpha opaque; written like any output image.
core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain = 4.0f);

}  // namespace mocap::io
