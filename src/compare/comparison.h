// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// A comparison of two inputs (compare_input.h), frame by frame: each pair gets the idiff
// statistics (io/image_compare.h: OpenImageIO on the files for two images, on the decoded RGBA8
// pictures otherwise) and libavfilter's SSIM and PSNR (metrics_backend.h), and a status.
//
// Frames are paired by frame number when both inputs are images or sequences; by their place in
// time (presentation time x A's frame rate, rounded) when both are videos, so that a dropped
// frame is one missing frame; and by position (the i-th picture of each) for a video against
// images. A video's pictures must also be shown at the same time, within a quarter of a frame.
// A frame one side lacks is reported as missing or extra. Pictures are read one pair at a time:
// memory does not grow with length.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "compare/compare_input.h"
#include "compare/metrics_backend.h"
#include "io/image_compare.h"

namespace mocap::compare {

// Worst last: a comparison's status is its frames' worst.
enum class FrameStatus {
    kPass,     // within every threshold
    kWarn,     // within the fail thresholds, beyond the warn thresholds
    kFail,     // beyond a fail threshold (pixels, --min-ssim, --min-psnr)
    kTime,     // presented at another time (videos)
    kMissing,  // in A, not in B
    kExtra,    // in B, not in A
    kSize,     // the pictures differ in size or channels
};

// "pass", "warn", "fail", "time", "missing", "extra", "size".
const char* StatusName(FrameStatus status);

struct CompareOptions {
    io::CompareThresholds pixels;
    std::optional<double> min_ssim;     // a frame with a lower SSIM fails
    std::optional<double> min_psnr_db;  // a frame with a lower PSNR fails
};

struct FrameSide {
    std::optional<int> number;  // frame number (a sequence's), or position (a video's)
    std::string file;           // the image file ("" for a video's picture)
    double time_s = std::numeric_limits<double>::quiet_NaN();  // a video's presentation time
    int width = 0, height = 0;
};

struct FrameResult {
    int index = 0;  // its place among the comparison's frames
    FrameSide a, b;
    FrameStatus status = FrameStatus::kPass;
    std::optional<io::CompareResult> pixels;  // when both sides are there and the same size
    std::optional<PictureScores> scores;      // likewise
    std::string why;                          // one line, for anything but a pass
    double seconds = 0;                       // wall time spent on it
    std::string Label() const;                // "frame 12", or "frame 12 / 14" when numbers differ
};

struct Comparison {
    CompareInput a, b;
    CompareOptions options;
    std::vector<FrameResult> frames;
    FrameStatus status = FrameStatus::kPass;  // the worst frame's
    int Count(FrameStatus s) const;
};

// Called for each frame that does not pass and whose pictures are both there, with them as
// RGBA8 (a report keeps some of them).
using DifferingFrame = std::function<core::Expected<void>(
    const FrameResult& frame, const core::Image& a, const core::Image& b)>;

core::Expected<Comparison> Compare(const CompareInput& a, const CompareInput& b,
                                   const CompareOptions& options,
                                   const DifferingFrame& on_differing = {});

}  // namespace mocap::compare
