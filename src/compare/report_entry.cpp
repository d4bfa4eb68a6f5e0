// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/report_entry.h"

#include <cmath>
#include <limits>

namespace mocap::compare {

ScoreSummary Summarise(const Comparison& c) {
    ScoreSummary s;
    double ssim_sum = 0, relative_mse_sum = 0;  // MSE over the peak squared, 10^(-PSNR/10)
    s.psnr_low_db = std::numeric_limits<double>::infinity();
    for (const FrameResult& f : c.frames) {
        if (!f.scores) continue;
        ++s.scored;
        relative_mse_sum += std::pow(10.0, -f.scores->psnr_db / 10);
        if (s.psnr_low_frame < 0 || f.scores->psnr_db < s.psnr_low_db) {
            s.psnr_low_db = f.scores->psnr_db;
            s.psnr_low_frame = f.index;
        }
        if (!std::isfinite(f.scores->ssim)) continue;  // not measured (a tiny picture)
        ++s.ssim_scored;
        ssim_sum += f.scores->ssim;
        if (s.ssim_low_frame < 0 || f.scores->ssim < s.ssim_low) {
            s.ssim_low = f.scores->ssim;
            s.ssim_low_frame = f.index;
        }
    }
    if (s.ssim_scored > 0) s.ssim_mean = ssim_sum / s.ssim_scored;
    if (s.scored > 0) {
        s.psnr_overall_db = -10 * std::log10(relative_mse_sum / s.scored);  // inf when all equal
    }
    return s;
}

const char* Verdict(FrameStatus status) {
    if (status == FrameStatus::kPass) return "PASS";
    if (status == FrameStatus::kWarn) return "WARNING";
    return "FAILURE";
}

}  // namespace mocap::compare
