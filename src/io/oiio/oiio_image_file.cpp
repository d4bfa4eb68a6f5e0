// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Image files through OpenImageIO (see io/image_file.h for the contract); part of the OIIO module.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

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

core::Expected<void> OpenImage(OIIO::ImageBuf* buf, const std::string& path, long long max_pixels) {
    *buf = OIIO::ImageBuf(path);
    if (!buf->init_spec(path, 0, 0)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot read the image: {}", OneLine(buf->geterror())));
    }
    const OIIO::ImageSpec& spec = buf->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.width > kMaxReadSide ||
        spec.height > kMaxReadSide ||
        static_cast<long long>(spec.width) * spec.height > max_pixels) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("image is {}x{} (expected at most {} pixels per side and {} "
                                       "in all)",
                                       spec.width, spec.height, kMaxReadSide, max_pixels));
    }
    return {};
}

bool CanWrite(const std::string& path) {
    auto out = OIIO::ImageOutput::create(path);
    return out != nullptr;
}

namespace {

// Opens `path`'s format, writes to a temporary file beside it with `write`, and renames it into
// place; on any failure the temporary file is removed and `path` is untouched.
core::Expected<void> WriteAtomically(const std::string& path, const OIIO::ImageSpec& spec,
                                     const std::function<bool(OIIO::ImageOutput&)>& write) {
    namespace fs = std::filesystem;
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        return OutputError(path, fmt::format("no image format for this extension (expected .png, "
                                             ".jpg, .tif or .exr; {})",
                                             OIIO::geterror()));
    }
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return OutputError(path, fmt::format("directory '{}' does not exist", dir.string()));
    }
    const std::string temp = core::TempPathBeside(path, target.extension().string());
    bool ok = out->open(temp, spec) && write(*out);
    const std::string message = out->geterror();
    ok = out->close() && ok;
    if (!ok) {
        fs::remove(temp, ec);
        return OutputError(path, fmt::format("could not write the image: {}", message));
    }
    fs::rename(temp, path, ec);
    if (ec) {
        fs::remove(temp, ec);
        return OutputError(path, fmt::format("could not rename into place: {}", ec.message()));
    }
    return {};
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
    return WriteAtomically(path, spec, [&](OIIO::ImageOutput& out) {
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
    return WriteAtomically(path, spec, [&](OIIO::ImageOutput& out) {
        return out.write_image(OIIO::TypeDesc::FLOAT, image.pixels);
    });
}

core::Expected<core::FloatImage> ReadLinearImage(const std::string& path, long long max_pixels) {
    const QuietStderr quiet;
    OIIO::ImageBuf buf;
    MOCAP_TRY(OpenImage(&buf, path, max_pixels));
    const OIIO::ImageSpec& spec = buf.spec();
    const bool integer = spec.format.is_floating_point() == false;
    if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot read the image: {}", OneLine(buf.geterror())));
    }
    const int n = spec.nchannels;
    std::vector<float> px(static_cast<std::size_t>(spec.width) * spec.height * n);
    buf.get_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, px.data());
    core::FloatImage image(spec.width, spec.height);
    for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i) {
        for (int c = 0; c < 4; ++c) {
            float v = c == 3 ? (n >= 4 ? px[i * n + 3] : 1.0f) : px[i * n + std::min(c, n - 1)];
            if (integer && c < 3) {
                v = core::SrgbToLinear(v);
            }
            image.data()[i * 4 + c] = v;
        }
    }
    return image;
}

core::Expected<core::Image> ReadImage(const std::string& path) {
    const QuietStderr quiet;
    OIIO::ImageBuf buf;
    MOCAP_TRY(OpenImage(&buf, path, kMaxReadPixels));
    if (!buf.read(0, 0, true, OIIO::TypeDesc::UINT8)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot read the image: {}", OneLine(buf.geterror())));
    }
    const OIIO::ImageSpec& spec = buf.spec();
    core::Image image(spec.width, spec.height);
    std::vector<std::uint8_t> pixels(static_cast<std::size_t>(spec.width) * spec.height *
                                     spec.nchannels);
    buf.get_pixels(buf.roi(), OIIO::TypeDesc::UINT8, pixels.data());
    for (std::size_t i = 0; i < static_cast<std::size_t>(spec.width) * spec.height; ++i) {
        for (int c = 0; c < 4; ++c) {
            std::uint8_t v = 255;
            if (spec.nchannels >= 3 && c < 3)
                v = pixels[i * spec.nchannels + c];
            else if (spec.nchannels < 3 && c < 3)
                v = pixels[i * spec.nchannels];
            else if (c == 3 && spec.nchannels == 4)
                v = pixels[i * 4 + 3];
            image.data()[i * 4 + c] = v;
        }
    }
    return image;
}

}  // namespace mocap::io::oiio
