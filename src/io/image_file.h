// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Image files through OpenImageIO: the format comes from the extension (png, jpg, tif, exr, ...).
// Writes go to a temporary file beside the target and are renamed into place when complete, so a
// failed write never leaves a partial image under the requested name. 8-bit formats receive the
// sRGB bytes as they are; float formats (exr) receive linear values (the sRGB curve undone).
//
// Frame patterns: `frames/%04d.png` (printf style, %d with optional zero-padded width) or
// `frames/####.png` (one digit per #) name one file per frame number.
#pragma once

#include <filesystem>
#include <string>

#include "core/expected.h"
#include "core/image.h"

namespace mocap::io {

class FramePattern {
  public:
    // Parses `path`; a path without a pattern is valid (has_pattern() false, one file).
    static core::Expected<FramePattern> Parse(const std::string& path);

    bool has_pattern() const { return width_ >= 0; }
    // The file for frame `frame` (the path itself when there is no pattern).
    std::string Path(int frame) const;
    const std::string& text() const { return text_; }

  private:
    std::string text_;
    std::string prefix_, suffix_;
    int width_ = -1;  // digits (0 = no padding); -1: no pattern
};

// True when OpenImageIO can write files with this path's extension (an error when the image
// module cannot be loaded; see image_backend.h).
core::Expected<bool> CanWrite(const std::string& path);

core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image);

// True for formats that keep linear float values (exr, hdr): write those with the overload below.
inline bool IsFloatFormat(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".exr" || ext == ".EXR" || ext == ".hdr" || ext == ".HDR";
}
// Writes linear RGBA floats (as half floats for exr).
core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image);

// Reads an image as 8-bit RGBA, as stored (sRGB for 8-bit formats).
core::Expected<core::Image> ReadImage(const std::string& path);

// Reads an image as linear RGBA floats: float formats (exr, hdr) as they are, integer formats
// (png, jpg, tif) with the sRGB curve undone. Fails past `max_pixels` (memory bound).
core::Expected<core::FloatImage> ReadLinearImage(const std::string& path,
                                                 long long max_pixels = 64ll << 20);

}  // namespace mocap::io
