// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_file.h"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "io/image_backend.h"

namespace mocap::io {

core::Expected<FramePattern> FramePattern::Parse(const std::string& path) {
    FramePattern p;
    p.text_ = path;
    const std::string name = std::filesystem::path(path).filename().string();
    const std::size_t name_start = path.size() - name.size();
    if (const std::size_t pct = name.find('%'); pct != std::string::npos) {
        std::size_t i = pct + 1;
        int width = 0;
        while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) {
            width = width * 10 + (name[i] - '0');
            if (width > 12) break;
            ++i;
        }
        if (i >= name.size() || name[i] != 'd' || width > 12) {
            return core::Error(
                core::ErrorKind::kUsage,
                fmt::format("output '{}': bad frame pattern (expected %d or %04d)", path));
        }
        p.prefix_ = path.substr(0, name_start + pct);
        p.suffix_ = path.substr(name_start + i + 1);
        p.width_ = width;
    } else if (const std::size_t hash = name.find('#'); hash != std::string::npos) {
        std::size_t end = hash;
        while (end < name.size() && name[end] == '#') ++end;
        p.prefix_ = path.substr(0, name_start + hash);
        p.suffix_ = path.substr(name_start + end);
        p.width_ = static_cast<int>(end - hash);
    }
    if (p.has_pattern() &&
        (p.suffix_.find('%') != std::string::npos || p.suffix_.find('#') != std::string::npos)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}' has more than one frame pattern", path));
    }
    return p;
}

std::string FramePattern::Path(int frame) const {
    if (!has_pattern()) return text_;
    return fmt::format("{}{:0{}d}{}", prefix_, frame, std::max(width_, 1), suffix_);
}

core::Expected<bool> CanWrite(const std::string& path) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->can_write(path);
}

core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->write_rgba8(path, image);
}

core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->write_linear(path, image);
}

core::Expected<core::Image> ReadImage(const std::string& path) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->read_rgba8(path);
}

core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, long long max_pixels) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->read_linear(path, max_pixels);
}

}  // namespace mocap::io
