// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/oiio/oiio_backend.h"

extern "C" __attribute__((visibility("default"))) const mocap::io::ImageBackend*
mocap_image_backend_v1() {
    using namespace mocap;
    using io::ImageBackend;
    namespace oiio = io::oiio;
    static const ImageBackend backend = {
        &oiio::CanWrite,
        static_cast<core::Expected<void> (*)(const std::string&, const core::ImageView&)>(
            &oiio::WriteImage),
        static_cast<core::Expected<void> (*)(const std::string&, const core::FloatImageView&)>(
            &oiio::WriteImage),
        &oiio::ReadImage,
        &oiio::ReadLinearImage,
        &oiio::CompareImageFiles,
        &oiio::ComparePixels,
        &oiio::WriteDiffImage,
        &oiio::DrawLabel,
    };
    return &backend;
}
