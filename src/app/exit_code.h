// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The CLI's exit codes, documented in README.md. Stable: scripts and CI jobs depend on them.
#pragma once

#include "core/error.h"

namespace mocap::app {

enum class ExitCode : int {
    kOk = 0,             // success
    kDiffer = 1,         // compare, golden: frames differ beyond the thresholds (or are missing)
    kUsage = 2,          // bad command line (unknown flag, bad value, missing argument)
    kInput = 3,          // an input file is missing, unreadable or malformed
    kOutput = 4,         // an output could not be written (nothing is left under its name)
    kGl = 5,             // no OpenGL context could be made, or rendering failed
    kDifferentSize = 6,  // compare: the images differ in size or channel count
    kBatchFailed = 7,    // batch: one or more clips failed (the others are done)
    kWarn = 8,           // compare, golden: within the fail thresholds, beyond the warn ones
    kInternal = 70,      // a bug: please report it
    kInterrupted = 130,  // stopped by SIGINT/SIGTERM (128 + SIGINT, as shells report it)
};

ExitCode ExitCodeFor(core::ErrorKind kind);

}  // namespace mocap::app
