// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// CPU time, for the per-stage figures of `render --json`: seconds of CPU the calling thread,
// or the whole process (every thread), has used since it started.
#pragma once

#include <time.h>

namespace mocap::core {

inline double CpuSeconds(clockid_t clock) {
    timespec ts{};
    clock_gettime(clock, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
inline double ThreadCpuSeconds() { return CpuSeconds(CLOCK_THREAD_CPUTIME_ID); }
inline double ProcessCpuSeconds() { return CpuSeconds(CLOCK_PROCESS_CPUTIME_ID); }

// Adds the calling thread's CPU seconds from construction to destruction to `*total`.
class ThreadCpuTimer {
  public:
    explicit ThreadCpuTimer(double* total) : total_(total), start_(ThreadCpuSeconds()) {}
    ~ThreadCpuTimer() { *total_ += ThreadCpuSeconds() - start_; }
    ThreadCpuTimer(const ThreadCpuTimer&) = delete;
    ThreadCpuTimer& operator=(const ThreadCpuTimer&) = delete;

  private:
    double* total_;
    double start_;
};

}  // namespace mocap::core
