// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_file.h"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

#include "core/file_io.h"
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

std::optional<int> FramePattern::FrameOf(std::string_view path) const {
    if (!has_pattern() || path.size() <= prefix_.size() + suffix_.size() ||
        path.substr(0, prefix_.size()) != prefix_ ||
        path.substr(path.size() - suffix_.size()) != suffix_) {
        return std::nullopt;
    }
    const std::string_view digits =
        path.substr(prefix_.size(), path.size() - prefix_.size() - suffix_.size());
    const std::size_t padding = static_cast<std::size_t>(std::max(width_, 1));
    if (digits.size() < padding || digits.size() > 9) return std::nullopt;
    if (digits.size() > padding && digits[0] == '0') return std::nullopt;
    int frame = 0;
    for (const char c : digits) {
        if (c < '0' || c > '9') return std::nullopt;
        frame = frame * 10 + (c - '0');
    }
    return frame;
}

core::Expected<bool> CanWrite(const std::string& path) {
    if (path == "-") {
        return core::Error(core::ErrorKind::kUsage,
                           "output '-': images and videos are not written to standard output "
                           "(expected a file name with an extension, e.g. out.png or out.mkv)");
    }
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->can_write(path);
}

namespace {

// The image library writes by name, choosing the format by the extension, so the staged file
// carries the target's extension; its errors are reported under the name the user gave.
template <typename View, typename Write>
core::Expected<std::string> Stage(const core::OutputTarget& target, const View& image,
                                  Write write) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    const std::string temp =
        core::StagingPath(target, std::filesystem::path(target.path).extension().string());
    auto written = (backend->*write)(temp, image);
    if (!written) {
        std::error_code ec;
        std::filesystem::remove(temp, ec);
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{target.path, 0, 0},
                           written.error().message());
    }
    return temp;
}

}  // namespace

core::Expected<std::string> StageImage(const core::OutputTarget& target,
                                       const core::ImageView& image) {
    return Stage(target, image, &ImageBackend::write_rgba8);
}

core::Expected<std::string> StageImage(const core::OutputTarget& target,
                                       const core::FloatImageView& image) {
    return Stage(target, image, &ImageBackend::write_linear);
}

core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image) {
    MOCAP_ASSIGN_OR_RETURN(const core::OutputTarget target, core::ResolveOutput(path));
    MOCAP_ASSIGN_OR_RETURN(const std::string temp, StageImage(target, image));
    return core::CommitStaged(temp, target);
}

core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image) {
    MOCAP_ASSIGN_OR_RETURN(const core::OutputTarget target, core::ResolveOutput(path));
    MOCAP_ASSIGN_OR_RETURN(const std::string temp, StageImage(target, image));
    return core::CommitStaged(temp, target);
}

core::Expected<core::Image> ReadImage(const std::string& path, int max_side) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->read_rgba8(path, max_side);
}

core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, int max_side) {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    return backend->read_linear(path, max_side);
}

}  // namespace mocap::io
