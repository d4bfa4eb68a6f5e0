// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Best-effort removal of this process's temporary output files when it crashes (SIGSEGV, SIGBUS,
// SIGILL, SIGFPE, SIGABRT): a library that fails without reporting it (Mesa's shader compiler
// under a tight memory cap) must not leave ".NAME.tmp-PID-N" files behind. Every folder a
// temporary file is made in is noted; the handler lists each with getdents64 and unlinks the
// names holding ".tmp-PID-" (only async-signal-safe calls), then dies by the same signal.
// Not installed under AddressSanitizer, whose own SIGSEGV report matters more.
#pragma once

#include <string>

namespace mocap::core {

// Installs the handlers (once; later calls do nothing). Call early in main().
void InstallCrashCleanup();

// Notes `dir` as a folder that may hold this process's temporary files. Thread-safe; at most
// 32 folders are kept (later ones are ignored), each shorter than 4096 bytes.
void NoteTempDirectory(const std::string& dir);

}  // namespace mocap::core
