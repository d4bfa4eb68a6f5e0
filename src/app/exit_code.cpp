// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/exit_code.h"

namespace mocap::app {

ExitCode ExitCodeFor(core::ErrorKind kind) {
    switch (kind) {
        case core::ErrorKind::kUsage:
            return ExitCode::kUsage;
        case core::ErrorKind::kInput:
            return ExitCode::kInput;
        case core::ErrorKind::kOutput:
            return ExitCode::kOutput;
        case core::ErrorKind::kGl:
            return ExitCode::kGl;
        case core::ErrorKind::kInterrupted:
            return ExitCode::kInterrupted;
        case core::ErrorKind::kInternal:
            return ExitCode::kInternal;
    }
    return ExitCode::kInternal;
}

}  // namespace mocap::app
