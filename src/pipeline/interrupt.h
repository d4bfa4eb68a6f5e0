// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// InterruptGuard: while alive, SIGINT and SIGTERM do not kill the process; they are recorded so
// long-running work (render, encode) can stop between frames, discard its temporary output and
// exit with ExitCode::kInterrupted. The previous handlers come back on destruction. Guards nest
// (a batch's guard around each render's): the outermost one installs the handlers and keeps the
// signal received until it goes, so a signal between two renders is not lost. While alive it is
// also the interrupt check of core::SetInterruptCheck: an output waiting for a FIFO's reader stops.
// Used by render, joints, warp and batch.
#pragma once

#include "core/error.h"
#include "core/expected.h"

namespace mocap::pipeline {

class InterruptGuard {
  public:
    InterruptGuard();
    ~InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

    // The signal received since the guard was made (SIGINT or SIGTERM), or 0.
    static int received();
};

// The kInterrupted error for `signal` (SIGINT or SIGTERM) arriving at frame `frame`: "interrupted
// by SIGINT at frame K; no output was kept".
core::Error InterruptedError(int signal, int frame);

// That error once the active guard has received a signal; nothing otherwise.
core::Expected<void> CheckInterrupted(int frame);

}  // namespace mocap::pipeline
