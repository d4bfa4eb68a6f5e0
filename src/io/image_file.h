// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Image files through OpenImageIO: the format comes from the extension (png, jpg, tif, exr, ...).
// Writes go to a temporary file beside the target and are renamed into place when complete, so a
// failed write never leaves a partial image under the requested name; a character device or FIFO
// (a link to /dev/null, a named pipe) receives the finished file's bytes (core::CommitStaged).
// 8-bit formats receive the sRGB bytes as they are; float formats (exr) receive linear values (the
// sRGB curve undone).
//
// Frame patterns: `frames/%04d.png` (printf style, %d with optional zero-padded width) or
// `frames/####.png` (one digit per #) name one file per frame number.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/expected.h"
#include "core/file_io.h"
#include "core/image.h"

namespace mocap::io {

class FramePattern {
  public:
    // Parses `path`; a path without a pattern is valid (has_pattern() false, one file).
    static core::Expected<FramePattern> Parse(const std::string& path);

    bool has_pattern() const { return width_ >= 0; }
    // The file for frame `frame` (the path itself when there is no pattern).
    std::string Path(int frame) const;
    // The frame whose file `path` is (the inverse of Path: the prefix, at least the padding's
    // digits with no extra leading zero, the suffix), or nullopt for any other path.
    std::optional<int> FrameOf(std::string_view path) const;
    const std::string& text() const { return text_; }

  private:
    std::string text_;
    std::string prefix_, suffix_;
    int width_ = -1;  // digits (0 = no padding); -1: no pattern
};

// True when OpenImageIO can write files with this path's extension (an error when the image
// module cannot be loaded; see image_backend.h). "-" is a usage error: no image goes to stdout.
core::Expected<bool> CanWrite(const std::string& path);

// Resolves `path` (core::ResolveOutput), writes the image through a temporary file and puts it in
// place (core::CommitStaged).
core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image);

// True for formats that keep linear float values (exr, hdr): write those with the overload below.
inline bool IsFloatFormat(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".exr" || ext == ".EXR" || ext == ".hdr" || ext == ".HDR";
}
// Writes linear RGBA floats (as half floats for exr).
core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image);

// For writers that put their files in place later (image sequences): writes the image to a fresh
// temporary file for `target` (core::StagingPath, with the target's extension) and returns its
// name; core::CommitStaged puts it in place. On failure nothing is left.
core::Expected<std::string> StageImage(const core::OutputTarget& target,
                                       const core::ImageView& image);
core::Expected<std::string> StageImage(const core::OutputTarget& target,
                                       const core::FloatImageView& image);

// Reading: every input image (a sky, a cubemap face, a floor texture, a compare input) is first
// checked to be a regular file (a FIFO or a link to /dev/zero is refused, never waited on or read
// without end), then its header against the read limits (at most 16384 pixels per side and
// 67108864 in all); the pixels are read in strips of rows. With `max_side` > 0, an image with a
// side over it is box-filtered down by the smallest integer factor that brings both sides within
// it, so memory holds what is kept, not what the file holds. A float format's values must be
// finite: the first NaN or infinity is an input error naming its pixel and channel. Errors are
// kInput, naming the file.

// Reads an image as 8-bit RGBA, as stored (sRGB for 8-bit formats).
core::Expected<core::Image> ReadImage(const std::string& path, int max_side = 0);

// Reads an image as linear RGBA floats: float formats (exr, hdr) as they are, integer formats
// (png, jpg, tif) with the sRGB curve undone (before any filtering).
core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, int max_side = 0);

}  // namespace mocap::io
