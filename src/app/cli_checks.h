// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// CLI11 checks the command line needs beyond CLI11's own: its Range and PositiveNumber let NaN
// through (every comparison with NaN is false), so every real-valued flag also gets Finite().
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace mocap::app {

inline CLI::Validator Finite() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            try {
                std::size_t used = 0;
                const double v = std::stod(text, &used);
                if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
            } catch (const std::exception&) {
                // Not a number at all: CLI11's own conversion reports it.
            }
            return {};
        },
        "FINITE");
}

}  // namespace mocap::app
