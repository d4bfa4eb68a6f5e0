// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The OpenImageIO implementations behind io::ImageBackend (compiled only into libmocap_oiio.so).
#pragma once

#include "io/image_backend.h"
#include "io/image_file.h"

namespace mocap::io::oiio {

bool CanWrite(const std::string& path);
core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image);
core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image);
core::Expected<core::Image> ReadImage(const std::string& path);
core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, long long max_pixels);
core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& thresholds);
core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain);

}  // namespace mocap::io::oiio

// The module's one export: its backend table (name and version checked by the loader).
extern "C" const mocap::io::ImageBackend* mocap_image_backend_v1();
