// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// FFmpeg's log, tamed: by default nothing is printed (errors reach the user as one line built
// from the failing call), but the last warning or error FFmpeg logged is kept, because the
// reason for a failure is often only there ("Specified pixel format ... is not supported").
// Verbose mode passes FFmpeg's informational messages through to stderr as well.
#pragma once

#include <string>

#include "core/error.h"

namespace mocap::video {

// Installs the log callback (idempotent; thread-safe).
void ConfigureFfmpegLog(bool verbose);

// The last warning/error FFmpeg logged since the previous call (trimmed), or "".
std::string TakeLastFfmpegMessage();

// The error for a failed FFmpeg call on the file `path`: "what: FFmpeg's text for `code` (the
// last message FFmpeg logged)"; code 0 adds no error text.
core::Error FfmpegError(core::ErrorKind kind, const std::string& path, const std::string& what,
                        int code);

}  // namespace mocap::video
