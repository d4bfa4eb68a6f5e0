// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/report_entry.h"

#include <cmath>
#include <limits>

namespace mocap::compare {

ScoreSummary Summarise(const Comparison& c) {
    ScoreSummary s;
    double ssim_sum = 0, psnr_sum = 0;
    int psnr_finite = 0;
    s.psnr_low_db = std::numeric_limits<double>::infinity();
    for (const FrameResult& f : c.frames) {
        if (!f.scores) continue;
        ++s.scored;
        ssim_sum += f.scores->ssim;
        if (std::isfinite(f.scores->psnr_db)) {
            psnr_sum += f.scores->psnr_db;
            ++psnr_finite;
        }
        if (s.ssim_low_frame < 0 || f.scores->ssim < s.ssim_low) {
            s.ssim_low = f.scores->ssim;
            s.ssim_low_frame = f.index;
        }
        if (s.psnr_low_frame < 0 || f.scores->psnr_db < s.psnr_low_db) {
            s.psnr_low_db = f.scores->psnr_db;
            s.psnr_low_frame = f.index;
        }
    }
    if (s.scored > 0) {
        s.ssim_mean = ssim_sum / s.scored;
        s.psnr_mean_db = psnr_finite > 0 ? psnr_sum / psnr_finite
                                         : std::numeric_limits<double>::infinity();
    }
    return s;
}

const char* Verdict(FrameStatus status) {
    if (status == FrameStatus::kPass) return "PASS";
    if (status == FrameStatus::kWarn) return "WARNING";
    return "FAILURE";
}

}  // namespace mocap::compare
