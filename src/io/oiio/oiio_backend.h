// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The OpenImageIO implementations behind io::ImageBackend (compiled only into libmocap_oiio.so).
#pragma once

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <memory>
#include <string>

#include "io/image_backend.h"
#include "io/image_file.h"

namespace mocap::io::oiio {

// Largest image read (any input image, whatever it is for): 64 M pixels and 16384 per side (the
// smallest GL_MAX_TEXTURE_SIZE that OpenGL 4.5 allows), checked from the header before any pixel
// is read. Pixels are then read in strips (RowReader), so memory is bounded by what is kept, not
// by what the file holds.
inline constexpr long long kMaxReadPixels = 64ll << 20;
inline constexpr int kMaxReadSide = 16384;

// An image file opened for reading in strips of rows: the path checked first to be a regular
// file (core::CheckInputFile: never a FIFO or a device), the header checked against
// kMaxReadPixels and kMaxReadSide. Errors are kInput naming the path, one line.
class RowReader {
  public:
    static core::Expected<std::unique_ptr<RowReader>> Open(const std::string& path);

    const OIIO::ImageSpec& spec() const { return input_->spec(); }
    int width() const { return spec().width; }
    int height() const { return spec().height; }
    int channels() const { return spec().nchannels; }
    // The rows a Read should start at multiples of (a tiled file's tile height; else 32).
    int strip_rows() const;
    // Reads rows [y0, y1) (y0 a multiple of strip_rows(), y1 at most y0 + strip_rows() or the
    // height), all channels, as floats into `out` (width * channels per row).
    core::Expected<void> Read(int y0, int y1, float* out);

  private:
    RowReader() = default;
    std::string path_;
    std::unique_ptr<OIIO::ImageInput> input_;
};

// While it lives, a QuietStderr keeps libraries from writing to stderr themselves (libpng prints
// "libpng error: ..." before OpenImageIO reports the same message): the CLI prints exactly one
// line per failure.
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
core::Expected<core::Image> ReadImage(const std::string& path, int max_side);
core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, int max_side);
core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& thresholds);
core::Expected<CompareResult> ComparePixels(const core::ImageView& a, const core::ImageView& b,
                                            const CompareThresholds& thresholds);
core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain);
core::Expected<void> DrawLabel(core::Image* image, int x, int y, const std::string& text, int size,
                               bool centred);

}  // namespace mocap::io::oiio

// The module's one export: its backend table (name and version checked by the loader).
extern "C" const mocap::io::ImageBackend* mocap_image_backend_v1();
