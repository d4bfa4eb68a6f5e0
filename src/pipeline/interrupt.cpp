// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "pipeline/interrupt.h"

#include <fmt/format.h>

#include <csignal>

#include "core/file_io.h"

namespace mocap::pipeline {
namespace {

volatile std::sig_atomic_t g_received = 0;
struct sigaction g_previous_int, g_previous_term;
int g_depth = 0;  // guards alive: only the outermost installs and restores the handlers

extern "C" void RecordSignal(int signal) { g_received = signal; }

}  // namespace

InterruptGuard::InterruptGuard() {
    if (g_depth++ > 0) return;  // inside another guard (a batch's renders): keep its state
    g_received = 0;
    struct sigaction action = {};
    action.sa_handler = RecordSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // blocking I/O resumes; the loop checks received()
    sigaction(SIGINT, &action, &g_previous_int);
    sigaction(SIGTERM, &action, &g_previous_term);
    core::SetInterruptCheck(&InterruptGuard::received);  // a wait for a FIFO's reader stops too
}

InterruptGuard::~InterruptGuard() {
    if (--g_depth > 0) return;
    core::SetInterruptCheck(nullptr);
    sigaction(SIGINT, &g_previous_int, nullptr);
    sigaction(SIGTERM, &g_previous_term, nullptr);
}

int InterruptGuard::received() { return g_received; }

core::Error InterruptedError(int signal, int frame) {
    return core::Error(core::ErrorKind::kInterrupted,
                       fmt::format("interrupted by {} at frame {}; no output was kept",
                                   core::SignalName(signal), frame));
}

core::Expected<void> CheckInterrupted(int frame) {
    if (const int signal = InterruptGuard::received()) return InterruptedError(signal, frame);
    return {};
}

}  // namespace mocap::pipeline
