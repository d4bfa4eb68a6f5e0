// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/check.h"

#include <cstdio>
#include <cstdlib>

namespace mocap::core {

void CheckFailed(const char* file, int line, const std::string& what) {
    std::fprintf(stderr, "internal error: check failed at %s:%d: %s\n", file, line, what.c_str());
    std::abort();
}

}  // namespace mocap::core
