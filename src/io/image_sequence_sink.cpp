// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_sequence_sink.h"

#include <fmt/format.h>

#include <filesystem>

#include "core/file_io.h"

namespace mocap::io {

core::Expected<void> ImageSequenceSink::Write(const Frame& frame) {
    const std::string path = pattern_.Path(frame.number);
    MOCAP_TRY(core::CheckOutputPath(path, inputs_));
    MOCAP_TRY(linear_ ? WriteImage(path, frame.linear) : WriteImage(path, frame.rgba));
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) bytes_ += size;
    return {};
}

std::string ImageSequenceSink::Describe() const {
    return fmt::format("image sequence {} ({})", pattern_.text(),
                       linear_ ? "linear half float" : "8-bit sRGB");
}

}  // namespace mocap::io
