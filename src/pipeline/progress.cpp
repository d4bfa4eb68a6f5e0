// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "pipeline/progress.h"

#include <fmt/format.h>
#include <unistd.h>

namespace mocap::pipeline {

ProgressLine::ProgressLine(std::FILE* out, bool enabled)
    : out_(out),
      enabled_(enabled && out && isatty(fileno(out))),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void ProgressLine::Update(int done, int total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double fps = elapsed > 0 ? done / elapsed : 0.0;
    std::string eta = "--:--";
    if (fps > 0) {
        const int left = static_cast<int>((total - done) / fps + 0.5);
        eta = fmt::format("{}:{:02d}", left / 60, left % 60);
    }
    fmt::print(out_, "\rframe {}/{}  {:.1f} fps  ETA {}\x1b[K", done, total, fps, eta);
    std::fflush(out_);
    printed_ = true;
}

void ProgressLine::Finish() {
    if (printed_) fmt::print(out_, "\n");
    printed_ = false;
}

}  // namespace mocap::pipeline
