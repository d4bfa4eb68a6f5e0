// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Image files through OpenImageIO (see io/image_file.h for the contract); part of the OIIO module.
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/file_io.h"
#include "core/srgb.h"
#include "io/oiio/oiio_backend.h"

namespace mocap::io::oiio {
namespace {

core::Error OutputError(const std::string& path, const std::string& what) {
    return core::Error(core::ErrorKind::kOutput, core::FileLoc{path, 0, 0}, what);
}

float SrgbToLinear(std::uint8_t v) { return core::SrgbToLinear(v / 255.0f); }

}  // namespace

QuietStderr::QuietStderr() {
    std::fflush(stderr);
    saved_ = dup(STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) dup2(null, STDERR_FILENO);
    if (null >= 0) close(null);
}

QuietStderr::~QuietStderr() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    dup2(saved_, STDERR_FILENO);
    close(saved_);
}

std::string OneLine(std::string message) {
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) {
        message.pop_back();
    }
    for (std::size_t i = message.find('\n'); i != std::string::npos; i = message.find('\n', i)) {
        message.replace(i, 1, "; ");
    }
    return message;
}

core::Expected<std::unique_ptr<RowReader>> RowReader::Open(const std::string& path) {
    if (auto checked = core::CheckInputFile(path, "an image file"); !checked) {
        // "cannot open: Permission denied" reads "cannot read the image: Permission denied", as
        // the image library's own failures do; "is a FIFO (expected an image file)" stays.
        const std::string& message = checked.error().message();
        constexpr std::string_view kOpen = "cannot open: ";
        if (message.compare(0, kOpen.size(), kOpen) != 0) return checked.error();
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           "cannot read the image: " + message.substr(kOpen.size()));
    }
    std::unique_ptr<RowReader> reader(new RowReader);
    reader->path_ = path;
    reader->input_ = OIIO::ImageInput::open(path);
    if (!reader->input_) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot read the image: {}", OneLine(OIIO::geterror())));
    }
    const OIIO::ImageSpec& spec = reader->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.width > kMaxReadSide ||
        spec.height > kMaxReadSide ||
        static_cast<long long>(spec.width) * spec.height > kMaxReadPixels) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("image is {}x{} (expected at most {} pixels per side and {} "
                                       "in all)",
                                       spec.width, spec.height, kMaxReadSide, kMaxReadPixels));
    }
    if (spec.deep || spec.depth > 1 || spec.nchannels < 1 || spec.nchannels > 64) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           "is a deep, volume or many-channel image (expected a 2D image with 1 "
                           "to 4 colour channels)");
    }
    return reader;
}

int RowReader::strip_rows() const { return spec().tile_width > 0 ? spec().tile_height : 32; }

core::Expected<void> RowReader::Read(int y0, int y1, float* out) {
    const OIIO::ImageSpec& s = spec();
    const bool ok = s.tile_width > 0
                        ? input_->read_tiles(0, 0, s.x, s.x + s.width, s.y + y0, s.y + y1, s.z,
                                             s.z + 1, 0, s.nchannels, OIIO::TypeDesc::FLOAT, out)
                        : input_->read_scanlines(0, 0, s.y + y0, s.y + y1, s.z, 0, s.nchannels,
                                                 OIIO::TypeDesc::FLOAT, out);
    if (!ok) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path_, 0, 0},
                           fmt::format("cannot read the image: {}", OneLine(input_->geterror())));
    }
    return {};
}

namespace {

// Reads `path` into RGBA floats (grey to RGB, alpha 1 where the file has none), box-filtered down
// by the smallest integer factor that brings both sides within `max_side` (0: kept as read).
// `linear`: colour channels of integer formats get the sRGB curve undone before filtering. A
// float format's values must be finite (a NaN or infinity is an input error naming its pixel).
// Memory: one strip of rows of the file, one output row of sums, and the output.
core::Expected<core::FloatImage> ReadScaled(const std::string& path, int max_side, bool linear) {
    const QuietStderr quiet;
    MOCAP_ASSIGN_OR_RETURN(std::unique_ptr<RowReader> reader, RowReader::Open(path));
    const OIIO::ImageSpec& spec = reader->spec();
    const int w = reader->width(), h = reader->height(), n = reader->channels();
    const bool integer = !spec.format.is_floating_point();
    const int alpha = spec.alpha_channel >= 0 && spec.alpha_channel < n ? spec.alpha_channel
                      : n == 4 || n == 2                                ? n - 1
                                                                        : -1;
    const int colour = n >= 3 ? 3 : 1;  // colour channels before any others
    int factor = 1;
    if (max_side > 0) {
        factor = std::max({1, (w + max_side - 1) / max_side, (h + max_side - 1) / max_side});
    }
    const int ow = (w + factor - 1) / factor, oh = (h + factor - 1) / factor;
    core::FloatImage image(ow, oh);
    const int strip = reader->strip_rows();
    std::vector<float> rows(static_cast<std::size_t>(strip) * w * n);
    std::vector<double> sums(static_cast<std::size_t>(ow) * 4, 0.0);
    // The sRGB curve as a table on 16-bit steps: exact for 8- and 16-bit files (a value k/255
    // is step 257k), and a pow per channel would be most of the time of a large image.
    std::vector<float> to_linear;
    if (integer && linear) {
        to_linear.resize(65536);
        for (int i = 0; i < 65536; ++i) to_linear[i] = core::SrgbToLinear(i / 65535.0f);
    }
    for (int y0 = 0; y0 < h; y0 += strip) {
        const int y1 = std::min(h, y0 + strip);
        MOCAP_TRY(reader->Read(y0, y1, rows.data()));
        for (int y = y0; y < y1; ++y) {
            const float* row = rows.data() + static_cast<std::size_t>(y - y0) * w * n;
            for (int x = 0; x < w; ++x) {
                const float* px = row + static_cast<std::size_t>(x) * n;
                float rgba[4];
                for (int c = 0; c < 3; ++c) rgba[c] = px[colour == 3 ? c : 0];
                rgba[3] = alpha >= 0 ? px[alpha] : 1.0f;
                if (!integer) {
                    for (int c = 0; c < n; ++c) {
                        if (std::isfinite(px[c])) continue;
                        const std::string name = c < static_cast<int>(spec.channelnames.size())
                                                     ? spec.channelnames[c]
                                                     : fmt::format("{}", c);
                        return core::Error(
                            core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                            fmt::format("pixel ({}, {}) channel {} is {} (expected finite "
                                        "values)",
                                        x, y, name, px[c]));
                    }
                }
                if (integer && linear) {
                    for (int c = 0; c < 3; ++c) {
                        rgba[c] = to_linear[static_cast<std::size_t>(
                            std::lround(std::clamp(rgba[c], 0.0f, 1.0f) * 65535.0f))];
                    }
                }
                double* sum = sums.data() + static_cast<std::size_t>(x / factor) * 4;
                for (int c = 0; c < 4; ++c) sum[c] += rgba[c];
            }
            if ((y + 1) % factor != 0 && y + 1 != h) continue;
            const int oy = y / factor;
            const int block_rows = y - oy * factor + 1;
            float* out = image.data() + static_cast<std::size_t>(oy) * ow * 4;
            for (int ox = 0; ox < ow; ++ox) {
                const int block_cols = std::min(factor, w - ox * factor);
                const double count = static_cast<double>(block_rows) * block_cols;
                for (int c = 0; c < 4; ++c) {
                    out[ox * 4 + c] = static_cast<float>(sums[ox * 4 + c] / count);
                    sums[ox * 4 + c] = 0.0;
                }
            }
        }
    }
    return image;
}

}  // namespace

bool CanWrite(const std::string& path) {
    auto out = OIIO::ImageOutput::create(path);
    return out != nullptr;
}

namespace {

// Whether OpenImageIO 2.4's writer `out` encodes into memory (an I/O proxy) correctly: its TIFF
// writer leaves out the image directory there (the file then reads as "missing ImageLength").
bool EncodesIntoMemory(OIIO::ImageOutput& out) {
    return out.supports("ioproxy") && std::string_view(out.format_name()) != "tiff";
}

// Whether the TIFF file `path` reads back: its directory, which libtiff writes last, and its last
// row (one strip's worth of memory, not the image's). False with the reason in `why`.
bool TiffReadsBack(const std::string& path, std::string* why) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        *why = OIIO::geterror();
        return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<unsigned char> row(spec.scanline_bytes());
    if (!in->read_scanline(spec.y + spec.height - 1, 0, spec.format, row.data())) {
        *why = in->geterror();
        return false;
    }
    return true;
}

// Removes a file when it goes out of scope, unless kept: a temporary file, whatever leaves the
// scope (an error, or an exception such as std::bad_alloc out of the image library).
struct RemovedUnlessKept {
    const std::string& path;
    bool keep = false;
    ~RemovedUnlessKept() {
        std::error_code ec;
        if (!keep) std::filesystem::remove(path, ec);
    }
};

// Writes the image to the new file `path` with `write`. OpenImageIO's writers do not all report
// a write that failed (under a file-size limit, ulimit -f, its PNG writer left a truncated file
// and said nothing), so the image is encoded into memory and its bytes written by
// core::WriteNewFile, which checks every write; a writer that cannot encode into memory (TIFF)
// writes the file itself, which is then read back (TiffReadsBack). On a failure `path` is gone.
core::Expected<void> WriteChecked(const std::string& path, OIIO::ImageOutput& out,
                                  const OIIO::ImageSpec& spec,
                                  const std::function<bool(OIIO::ImageOutput&)>& write) {
    RemovedUnlessKept written{path};
    const bool in_memory = EncodesIntoMemory(out);
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    bool ok = (!in_memory || out.set_ioproxy(&memory)) && out.open(path, spec) && write(out);
    const std::string message = out.geterror();
    ok = out.close() && ok;
    if (!ok) return OutputError(path, fmt::format("could not write the image: {}", message));
    if (in_memory) {
        if (auto saved = core::WriteNewFile(path, encoded); !saved) {
            return OutputError(
                path, fmt::format("could not write the image: {}", saved.error().message()));
        }
    } else if (std::string why; !TiffReadsBack(path, &why)) {
        return OutputError(path, fmt::format("could not write the image: what was written does "
                                             "not read back ({}; a full disk or a file-size "
                                             "limit?)",
                                             why));
    }
    written.keep = true;
    return {};
}

// Writes the image in `path`'s format to `path`: a fresh name the io layer stages the output
// under (io::StageImage, io::WriteDiffImage), which puts it in place itself once complete and
// has checked its folder, so nothing is renamed here. On a failure `path` is gone.
core::Expected<void> WriteNew(const std::string& path, const OIIO::ImageSpec& spec,
                              const std::function<bool(OIIO::ImageOutput&)>& write) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        return OutputError(path, fmt::format("no image format for this extension (expected .png, "
                                             ".jpg, .tif or .exr; {})",
                                             OIIO::geterror()));
    }
    return WriteChecked(path, *out, spec, write);
}

bool DropsAlpha(const std::string& path) {
    const std::string ext = std::filesystem::path(path).extension().string();
    return ext == ".jpg" || ext == ".jpeg" || ext == ".JPG" || ext == ".JPEG";
}

}  // namespace

core::Expected<void> WriteImage(const std::string& path, const core::ImageView& image) {
    const bool is_float = IsFloatFormat(path);
    const bool drop_alpha = DropsAlpha(path);  // JPEG has no alpha channel
    OIIO::ImageSpec spec(image.width, image.height, drop_alpha ? 3 : 4,
                         is_float ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
    if (drop_alpha) spec.alpha_channel = -1;
    spec.attribute("oiio:ColorSpace", is_float ? "Linear" : "sRGB");
    spec.attribute("Software", "mocap-render");
    return WriteNew(path, spec, [&](OIIO::ImageOutput& out) {
        if (!is_float && !drop_alpha) {
            return out.write_image(OIIO::TypeDesc::UINT8, image.pixels, 4, image.stride);
        }
        // Repack: linear floats for float formats (the sRGB curve undone), RGB bytes for JPEG.
        const int channels = spec.nchannels;
        const std::size_t count = static_cast<std::size_t>(image.width) * image.height;
        std::vector<float> floats(is_float ? count * 4 : 0);
        std::vector<std::uint8_t> bytes(is_float ? 0 : count * 3);
        for (int y = 0; y < image.height; ++y) {
            const std::uint8_t* row = image.row(y);
            for (int x = 0; x < image.width; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * image.width + x;
                for (int c = 0; c < channels; ++c) {
                    if (is_float) {
                        floats[i * 4 + c] =
                            c < 3 ? SrgbToLinear(row[x * 4 + c]) : row[x * 4 + 3] / 255.0f;
                    } else {
                        bytes[i * 3 + c] = row[x * 4 + c];
                    }
                }
            }
        }
        return is_float ? out.write_image(OIIO::TypeDesc::FLOAT, floats.data())
                        : out.write_image(OIIO::TypeDesc::UINT8, bytes.data());
    });
}

core::Expected<void> WriteImage(const std::string& path, const core::FloatImageView& image) {
    if (!IsFloatFormat(path)) {
        return OutputError(path, "linear float frames need a float format (expected .exr)");
    }
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::HALF);
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("Software", "mocap-render");
    return WriteNew(path, spec, [&](OIIO::ImageOutput& out) {
        return out.write_image(OIIO::TypeDesc::FLOAT, image.pixels);
    });
}

core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, int max_side) {
    return ReadScaled(path, max_side, true);
}

core::Expected<core::Image> ReadImage(const std::string& path, int max_side) {
    MOCAP_ASSIGN_OR_RETURN(const core::FloatImage stored, ReadScaled(path, max_side, false));
    core::Image image(stored.width(), stored.height());
    const std::size_t count = static_cast<std::size_t>(stored.width()) * stored.height() * 4;
    for (std::size_t i = 0; i < count; ++i) {
        image.data()[i] = static_cast<std::uint8_t>(
            std::lround(std::clamp(stored.data()[i], 0.0f, 1.0f) * 255.0f));
    }
    return image;
}

}  // namespace mocap::io::oiio
