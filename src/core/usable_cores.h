// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The number of cores this process may run on: its CPU affinity (what a batch scheduler such as
// Slurm, or taskset, leaves it), not the machine's core count that
// std::thread::hardware_concurrency reports. At least 1.
#pragma once

#include <sched.h>

#include <thread>

namespace mocap::core {

inline int UsableCores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) {
        return CPU_COUNT(&set);
    }
    const unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? static_cast<int>(n) : 1;
}

}  // namespace mocap::core
