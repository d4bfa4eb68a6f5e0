// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/compare_input.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <optional>

#include "core/file_io.h"
#include "io/image_file.h"
#include "video/muxer.h"

namespace mocap::compare {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, 12> kImageExtensions = {".png", ".jpg",  ".jpeg", ".exr",
                                                               ".tif", ".tiff", ".bmp",  ".tga",
                                                               ".hdr", ".webp", ".ppm",  ".dpx"};

bool IsImageFile(const std::string& name) {
    return std::any_of(kImageExtensions.begin(), kImageExtensions.end(),
                       [&](std::string_view ext) { return core::HasExtension(name, ext); });
}

// The last run of digits in the file name's stem.
std::optional<int> LastNumber(const std::string& stem) {
    std::size_t end = stem.size();
    while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
    std::size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
    if (begin == end || end - begin > 9) return std::nullopt;
    return std::stoi(stem.substr(begin, end - begin));
}

core::Error InputError(const std::string& path, const std::string& what) {
    return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0}, what);
}

// Sorts by number; two files with one number are an error.
core::Expected<void> SortByNumber(const std::string& text, const std::string& if_empty,
                                  std::vector<FrameFile>* files) {
    std::sort(files->begin(), files->end(),
              [](const FrameFile& x, const FrameFile& y) { return x.number < y.number; });
    for (std::size_t i = 1; i < files->size(); ++i) {
        if ((*files)[i].number == (*files)[i - 1].number) {
            return InputError(
                text, fmt::format("'{}' and '{}' are both frame {} (expected one "
                                  "file per frame)",
                                  (*files)[i - 1].path, (*files)[i].path, (*files)[i].number));
        }
    }
    if (files->empty()) {
        return InputError(text, if_empty);
    }
    return {};
}

// The files in `dir` for which `frame_of` gives a number.
template <typename FrameOf>
core::Expected<std::vector<FrameFile>> ListFolder(const std::string& text, const fs::path& dir,
                                                  FrameOf frame_of) {
    std::vector<FrameFile> files;
    std::error_code ec;
    fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec);
    if (ec) return InputError(text, fmt::format("cannot read the folder: {}", ec.message()));
    for (const fs::directory_entry& entry : it) {
        const std::string path = (dir.empty() ? entry.path().filename() : entry.path()).string();
        if (const std::optional<int> number = frame_of(path)) files.push_back({*number, path});
    }
    return files;
}

}  // namespace

const char* InputKindName(InputKind kind) {
    switch (kind) {
        case InputKind::kImage:
            return "image";
        case InputKind::kSequence:
            return "sequence";
        case InputKind::kVideo:
            return "video";
    }
    return "?";
}

core::Expected<CompareInput> ResolveCompareInput(const std::string& text) {
    CompareInput input;
    input.text = text;
    // A name that is not a valid pattern ("50%.png") is a plain file name.
    // An existing file or folder is what it names, even with '#' or "%d" in its name.
    std::error_code ec;
    const bool exists = fs::exists(fs::symlink_status(text, ec));
    const auto parsed = io::FramePattern::Parse(text);
    const io::FramePattern pattern = parsed && !exists ? *parsed : *io::FramePattern::Parse("");
    if (pattern.has_pattern()) {
        input.kind = InputKind::kSequence;
        MOCAP_ASSIGN_OR_RETURN(
            input.files, ListFolder(text, fs::path(text).parent_path(),
                                    [&](const std::string& p) { return pattern.FrameOf(p); }));
        MOCAP_TRY(
            SortByNumber(text,
                         fmt::format("no file matches the pattern (expected files such as '{}')",
                                     pattern.Path(1)),
                         &input.files));
    } else if (fs::is_directory(text, ec)) {
        input.kind = InputKind::kSequence;
        MOCAP_ASSIGN_OR_RETURN(
            input.files, ListFolder(text, fs::path(text), [](const std::string& p) {
                const fs::path path(p);
                return IsImageFile(p) ? LastNumber(path.stem().string()) : std::nullopt;
            }));
        MOCAP_TRY(SortByNumber(
            text, "holds no image file (expected images numbered by frame, such as 0001.png)",
            &input.files));
    } else if (video::IsVideoPath(text)) {
        input.kind = InputKind::kVideo;
    } else {
        input.files.push_back({0, text});
    }
    return input;
}

}  // namespace mocap::compare
