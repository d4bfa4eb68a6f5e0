// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The OpenImageIO implementations behind io::ImageBackend (compiled only into libmocap_oiio.so).
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <string>

#include "io/image_backend.h"
#include "io/image_file.h"

namespace mocap::io::oiio {

// Largest image read (ReadImage, the compare inputs; ReadLinearImage takes its own bound): 64 M
// pixels, so memory is bounded by this, not by what a file's header claims.
inline constexpr long long kMaxReadPixels = 64ll << 20;
// Largest side of an image read: the smallest GL_MAX_TEXTURE_SIZE that OpenGL 4.5 allows.
inline constexpr int kMaxReadSide = 16384;

// Reads `path`'s header into `buf` (pixels not yet read) and checks its size: 1 to `max_pixels`
// pixels, at most kMaxReadSide per side. Errors are kInput, one line. While it lives, a QuietStderr
// keeps libraries from writing to stderr themselves (libpng prints "libpng error: ..." before
// OpenImageIO reports the same message): the CLI prints exactly one line per failure.
core::Expected<void> OpenImage(OIIO::ImageBuf* buf, const std::string& path, long long max_pixels);
class QuietStderr {
  public:
    QuietStderr();
    ~QuietStderr();
    QuietStderr(const QuietStderr&) = delete;
    QuietStderr& operator=(const QuietStderr&) = delete;

  private:
    int saved_ = -1;
};
// OpenImageIO's error text (often several lines) as one line.
std::string OneLine(std::string message);

bool CanWrite(const std::string& path);
core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image);
core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image);
core::Expected<core::Image> ReadImage(const std::string& path);
core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, long long max_pixels);
core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& thresholds);
core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain);
core::Expected<void> DrawLabel(core::Image* image, int x, int y, const std::string& text, int size);

}  // namespace mocap::io::oiio

// The module's one export: its backend table (name and version checked by the loader).
extern "C" const mocap::io::ImageBackend* mocap_image_backend_v1();
