// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The comparison as a static HTML report in a folder: DIR/index.html (no framework, no network:
// it works from file://) and DIR/frames/ with the pictures of the worst frames. The page has a
// summary table (entries worst first), per entry a plot of SSIM and PSNR over the frames, a table
// of the frames that did not pass (worst first), and for each of the worst (at most
// kFramesShown per entry) the expected picture (A), the actual one (B), their difference
// amplified, and a slider and a blink view of A over B. The page counts its pictures and the
// broken ones on <body data-images data-broken>, which the browser test reads.
//
// Pictures are staged in a folder of their own while the comparison runs and replace the old
// report's only when the page is written, so a failed run leaves the previous report whole.
#pragma once

#include <memory>
#include <span>
#include <string>

#include "compare/comparison.h"
#include "compare/report_entry.h"

namespace mocap::compare {

inline constexpr int kFramesShown = 12;
inline constexpr float kDiffGain = 4.0f;

class HtmlReport {
  public:
    // Makes `dir` (and its parents) if it is not there; kOutput if it is not a folder, holds
    // files that are not an earlier report, or would replace one of `inputs` (files or folders).
    static core::Expected<std::unique_ptr<HtmlReport>> Begin(const std::string& dir,
                                                             std::span<const std::string> inputs);
    ~HtmlReport();  // removes the staged pictures unless Finish succeeded

    // The callback for Compare of entry `entry` (its place in Finish's list): keeps the
    // pictures of the worst frames.
    DifferingFrame Keeper(int entry);

    // Writes index.html for `entries` and puts the staged pictures in place.
    core::Expected<void> Finish(std::span<const ReportEntry> entries);

  private:
    struct Impl;
    explicit HtmlReport(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace mocap::compare
