// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_compare.h"

#include "io/image_backend.h"

namespace mocap::io {

core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& thresholds) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->compare(a, b, thresholds);
}

core::Expected<CompareResult> ComparePixels(const core::ImageView& a, const core::ImageView& b,
                                            const CompareThresholds& thresholds) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->compare_pixels(a, b, thresholds);
}

core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->write_diff(a, b, out, gain);
}

}  // namespace mocap::io
