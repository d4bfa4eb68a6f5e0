// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The comparison as JSON: per entry its inputs, thresholds, counts, summary and every frame's
// figures. Infinite PSNR/SSIM dB (identical pictures) are written as null.
#pragma once

#include <nlohmann/json.hpp>
#include <span>

#include "compare/report_entry.h"

namespace mocap::compare {

nlohmann::ordered_json JsonReport(std::span<const ReportEntry> entries);

}  // namespace mocap::compare
