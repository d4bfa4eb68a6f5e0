// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// What the reports (JSON, JUnit, HTML) are written from: one named comparison for `compare`, one
// per golden for `golden check`.
#pragma once

#include <string>
#include <vector>

#include "compare/comparison.h"

namespace mocap::compare {

struct ReportEntry {
    std::string name;  // a test suite's name: "a.png vs b.png", or the golden's name
    Comparison comparison;
    std::string note;  // shown with the entry when it fails (the renderer against the goldens')
};

// Summary figures over a comparison's scored frames. The clip's PSNR is ffmpeg's psnr "average":
// from the frames' mean MSE, so identical frames (infinite PSNR) count as error-free rather than
// being left out or making the mean infinite.
struct ScoreSummary {
    int scored = 0;       // frames with figures
    int ssim_scored = 0;  // of them, with an SSIM (pictures of at least 8x8)
    double ssim_mean = 0, ssim_low = 1, psnr_overall_db = 0, psnr_low_db = 0;
    int ssim_low_frame = -1, psnr_low_frame = -1;  // indices into frames
};
ScoreSummary Summarise(const Comparison& c);

// "PASS", "WARNING", "FAILURE" (idiff's words) for the comparison's status.
const char* Verdict(FrameStatus status);

}  // namespace mocap::compare
