// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_compare.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/file_io.h"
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
    const std::string inputs[] = {a, b};
    MOCAP_ASSIGN_OR_RETURN(const core::OutputTarget target, core::ResolveOutput(out, inputs));
    // Written through a staged file with the target's extension (the library picks the format by
    // it), then put in place: a FIFO or device is written into, never replaced.
    const std::string temp =
        core::StagingPath(target, std::filesystem::path(target.path).extension().string());
    auto written = backend->write_diff(a, b, temp, gain);
    if (!written) {
        std::error_code ec;
        std::filesystem::remove(temp, ec);
        if (written.error().kind() != core::ErrorKind::kOutput) return written.error();
        // The library's words name the staged file; say it of the user's.
        const std::filesystem::path folder = std::filesystem::path(temp).parent_path();
        const bool writable = ::access(folder.empty() ? "." : folder.c_str(), W_OK) == 0;
        return core::Error(
            core::ErrorKind::kOutput, core::FileLoc{out, 0, 0},
            writable ? "could not write the image"
                     : fmt::format("could not write the image: {}", std::strerror(errno)));
    }
    return core::CommitStaged(temp, target);
}

}  // namespace mocap::io
