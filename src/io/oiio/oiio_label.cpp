// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Text labels (contact sheets) with OpenImageIO's render_text and the DejaVu Sans font.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <filesystem>

#include "io/oiio/oiio_backend.h"

namespace mocap::io::oiio {
namespace {

// Debian's fonts-dejavu-core; OIIO would otherwise look only for its own bundled fonts.
constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// `text` with each non-ASCII character (a UTF-8 lead byte and its continuation bytes, or a
// stray byte) as one '?'.
std::string AsciiOnly(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (unsigned char c : text) {
        if (c < 0x80) {
            out += static_cast<char>(c);
        } else if ((c & 0xC0) != 0x80) {
            out += '?';  // a lead byte (or a stray one); its continuation bytes are dropped
        }
    }
    return out;
}

}  // namespace

core::Expected<void> DrawLabel(core::Image* image, int x, int y, const std::string& utf8, int size,
                               bool centred) {
    const std::string text = AsciiOnly(utf8);
    if (!std::filesystem::exists(kFont)) {
        return core::Error(core::ErrorKind::kInternal,
                           fmt::format("labels need the font {} (apt-get install "
                                       "fonts-dejavu-core)",
                                       kFont));
    }
    OIIO::ImageSpec spec(image->width(), image->height(), 4, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf buf(spec, image->data());  // wraps the pixels, no copy
    const float shadow[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    const float white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    const int offset = std::max(1, size / 14);
    const auto align =
        centred ? OIIO::ImageBufAlgo::TextAlignX::Center : OIIO::ImageBufAlgo::TextAlignX::Left;
    if (!OIIO::ImageBufAlgo::render_text(buf, x + offset, y + offset, text, size, kFont, shadow,
                                         align) ||
        !OIIO::ImageBufAlgo::render_text(buf, x, y, text, size, kFont, white, align)) {
        return core::Error(core::ErrorKind::kInternal,
                           fmt::format("cannot draw the label '{}': {}", text, buf.geterror()));
    }
    return {};
}

}  // namespace mocap::io::oiio
