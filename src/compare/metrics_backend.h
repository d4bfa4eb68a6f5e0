// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// SSIM and PSNR of two pictures, scored by FFmpeg's own `ssim` and `psnr` filters through
// libavfilter, so the figures are the ones `ffmpeg -lavfi ssim` and `-lavfi psnr` print for the
// same pair. libavfilter's dependency tree is large (about 30 more libraries, 12 MB resident), so
// it lives in a module (libmocap_lavfi.so, see core/plugin_module.h; $MOCAP_METRICS_MODULE)
// loaded the first time a comparison scores a frame.
#pragma once

#include "core/expected.h"

struct AVFrame;

namespace mocap::compare {

// The ssim filter works on 8x8 windows: on a smaller picture its figure is noise (0, NaN, -3),
// so there SSIM is not measured (NaN: no --min-ssim verdict, "n/a" in reports).
inline constexpr int kMinSsimSide = 8;

// libavfilter's per-frame figures, as its filters put them in the frame's metadata.
struct PictureScores {
    double ssim = 0;     // ssim "All": the planes' SSIM weighted by their size, 0..1; NaN: n/a
    double ssim_db = 0;  // -10 log10(1 - ssim); infinite for identical pictures
    double psnr_db = 0;  // psnr "psnr_avg" (over the planes' average MSE); infinite when equal
    double mse = 0;      // psnr "mse_avg", in code values squared
};

struct MetricsBackend {
    // Scores two pictures of the same size. Their pixel formats may differ: libavfilter
    // converts both to a format the filters take, as the ffmpeg command does.
    core::Expected<PictureScores> (*score)(const AVFrame& a, const AVFrame& b);
    // libavfilter's version, e.g. "8.44.100".
    const char* (*version)();
};

// Loads the module once (thread-safe) and returns its table.
core::Expected<const MetricsBackend*> GetMetricsBackend();

}  // namespace mocap::compare
