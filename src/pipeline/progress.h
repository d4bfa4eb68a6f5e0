// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ProgressLine: one status line on a terminal, rewritten in place ("frame 120/300  41.2 fps
// ETA 0:04"), at most ten times a second, and ended with a newline by Finish(). Disabled (prints
// nothing) when the stream is not a terminal or the user asked for --quiet.
#pragma once

#include <chrono>
#include <cstdio>

namespace mocap::pipeline {

class ProgressLine {
  public:
    // Enabled only when `enabled` and `out` is a terminal.
    ProgressLine(std::FILE* out, bool enabled);

    // `done` of `total` frames are complete.
    void Update(int done, int total);
    // Ends the line (when anything was printed).
    void Finish();

  private:
    std::FILE* out_;
    bool enabled_;
    bool printed_ = false;
    std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace mocap::pipeline
