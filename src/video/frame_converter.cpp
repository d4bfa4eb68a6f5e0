// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/frame_converter.h"

#include <fmt/format.h>

#include <algorithm>

extern "C" {
#include <libavutil/mem.h>
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>
}

namespace mocap::video {
namespace {

// Band sizes are rounded up to these (pixels, rows), so that the band's conversion context is
// rebuilt only when the changed rectangle grows past a step, not on every frame.
constexpr int kBandWidthStep = 64;
constexpr int kBandHeightStep = 32;
// Band columns start on this many pixels (64 bytes of RGBA), for swscale's aligned loads.
constexpr int kBandColumnAlign = 16;
// Scratch rows are padded to this many bytes.
constexpr int kScratchRowAlign = 64;

int RoundUp(int value, int step) { return (value + step - 1) / step * step; }

struct SwsDeleter {
    void operator()(SwsContext* c) const { sws_freeContext(c); }
};
struct AvDeleter {
    void operator()(std::uint8_t* p) const { av_free(p); }
};

// Sets [*lo, *hi) to `length` (<= size) pixels from *lo on an axis of `size`, moving the start
// back where the end would pass the axis.
void GrowRange(int length, int size, int* lo, int* hi) {
    *hi = *lo + length;
    if (*hi > size) {
        *hi = size;
        *lo = size - length;
    }
}

}  // namespace

struct FrameConverter::State {
    int width = 0, height = 0;
    PlaneFormat format = PlaneFormat::kYuv420Bt709;
    std::unique_ptr<SwsContext, SwsDeleter> whole;
    // The band conversion (band_width x band_height) and its output planes.
    std::unique_ptr<SwsContext, SwsDeleter> band;
    int band_width = 0, band_height = 0;
    std::unique_ptr<std::uint8_t, AvDeleter> scratch;
    Planes scratch_planes;

    bool yuv() const { return format == PlaneFormat::kYuv420Bt709; }

    // A context for w x h frames in this format.
    std::unique_ptr<SwsContext, SwsDeleter> MakeContext(int w, int h) const {
        const AVPixelFormat out = yuv() ? AV_PIX_FMT_YUV420P : AV_PIX_FMT_0RGB32;
        std::unique_ptr<SwsContext, SwsDeleter> c(sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, out,
                                                                 SWS_BILINEAR | SWS_ACCURATE_RND,
                                                                 nullptr, nullptr, nullptr));
        if (c && yuv()) {
            // sRGB RGB in (full range) to BT.709 Y'CbCr, limited range.
            const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
            sws_setColorspaceDetails(c.get(), bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
        }
        return c;
    }

    // Makes the band context and scratch planes w x h, unless they already are.
    core::Expected<void> SizeBand(int w, int h) {
        if (band && w == band_width && h == band_height) return {};
        band = MakeContext(w, h);
        if (!band) {
            return core::Error(
                core::ErrorKind::kOutput,
                fmt::format("cannot set up the colour conversion of a {}x{} band", w, h));
        }
        band_width = w;
        band_height = h;
        Planes& p = scratch_planes;
        if (yuv()) {
            p.stride[0] = RoundUp(w, kScratchRowAlign);
            p.stride[1] = p.stride[2] = RoundUp(w / 2, kScratchRowAlign);
        } else {
            p.stride[0] = RoundUp(w * 4, kScratchRowAlign);
            p.stride[1] = p.stride[2] = 0;
        }
        const std::size_t luma = static_cast<std::size_t>(p.stride[0]) * h;
        const std::size_t chroma = static_cast<std::size_t>(p.stride[1]) * (h / 2);
        scratch.reset(static_cast<std::uint8_t*>(av_malloc(luma + 2 * chroma)));
        if (!scratch)
            return core::Error(core::ErrorKind::kOutput, "out of memory (colour conversion)");
        p.data[0] = scratch.get();
        p.data[1] = yuv() ? p.data[0] + luma : nullptr;
        p.data[2] = yuv() ? p.data[1] + chroma : nullptr;
        return {};
    }
};

FrameConverter::FrameConverter(std::unique_ptr<State> state) : state_(std::move(state)) {}
FrameConverter::~FrameConverter() = default;

core::Expected<std::unique_ptr<FrameConverter>> FrameConverter::Create(int width, int height,
                                                                       PlaneFormat format) {
    auto state = std::make_unique<State>();
    state->width = width;
    state->height = height;
    state->format = format;
    state->whole = state->MakeContext(width, height);
    if (!state->whole) {
        return core::Error(
            core::ErrorKind::kOutput,
            fmt::format("cannot set up the colour conversion of {}x{} frames", width, height));
    }
    return std::unique_ptr<FrameConverter>(new FrameConverter(std::move(state)));
}

core::Expected<void> FrameConverter::Convert(const core::ImageView& frame, const Planes& out) {
    State& s = *state_;
    const std::uint8_t* in[1] = {frame.pixels};
    const int in_stride[1] = {frame.stride};
    if (sws_scale(s.whole.get(), in, in_stride, 0, s.height, out.data, out.stride) < 0) {
        return core::Error(core::ErrorKind::kOutput, "the colour conversion failed");
    }
    return {};
}

core::Expected<void> FrameConverter::ConvertChanged(const core::ImageView& frame,
                                                    const core::PixelRect& changed,
                                                    const Planes& out) {
    State& s = *state_;
    const int w = s.width, h = s.height;
    const core::PixelRect c{std::max(changed.x0, 0), std::max(changed.y0, 0),
                            std::min(changed.x1, w), std::min(changed.y1, h)};
    if (c.empty()) return {};
    if (c == core::PixelRect{0, 0, w, h}) return Convert(frame, out);
    // The output pixels the change reaches: whole chroma pairs (even columns and rows), and
    // for 4:2:0 the chroma rows the vertical filter reaches.
    const int reach = s.yuv() ? kChromaReach : 0;
    const int x0 = c.x0 & ~1, x1 = std::min(w, (c.x1 + 1) & ~1);
    const int y0 = std::max(0, (c.y0 - reach) & ~1);
    const int y1 = std::min(h, (c.y1 + reach + 1) & ~1);
    // The band converted: those pixels with kFilterMargin rows of context each side, grown to
    // the size steps; its start column aligned.
    const int margin = s.yuv() ? kFilterMargin : 0;
    int bx0 = x0 / kBandColumnAlign * kBandColumnAlign, bx1 = 0;
    int by0 = std::max(0, y0 - margin), by1 = 0;
    GrowRange(std::min(w, RoundUp(x1 - bx0, kBandWidthStep)), w, &bx0, &bx1);
    GrowRange(std::min(h, RoundUp(std::min(h, y1 + margin) - by0, kBandHeightStep)), h, &by0, &by1);
    MOCAP_TRY(s.SizeBand(bx1 - bx0, by1 - by0));

    const std::uint8_t* in[1] = {frame.row(by0) + static_cast<std::size_t>(bx0) * 4};
    const int in_stride[1] = {frame.stride};
    const Planes& band = s.scratch_planes;
    if (sws_scale(s.band.get(), in, in_stride, 0, s.band_height, band.data, band.stride) < 0) {
        return core::Error(core::ErrorKind::kOutput, "the colour conversion failed");
    }

    // Keep rows y0..y1, columns x0..x1 of it (all exact: inside the margins, or at the
    // frame's own edges).
    auto copy_rect = [](const std::uint8_t* from, int from_stride, std::uint8_t* to, int to_stride,
                        int bytes, int rows) {
        for (int r = 0; r < rows; ++r) {
            std::copy_n(from + static_cast<std::ptrdiff_t>(r) * from_stride, bytes,
                        to + static_cast<std::ptrdiff_t>(r) * to_stride);
        }
    };
    const int pixel_bytes = s.yuv() ? 1 : 4;
    copy_rect(band.data[0] + static_cast<std::ptrdiff_t>(y0 - by0) * band.stride[0] +
                  (x0 - bx0) * pixel_bytes,
              band.stride[0],
              out.data[0] + static_cast<std::ptrdiff_t>(y0) * out.stride[0] + x0 * pixel_bytes,
              out.stride[0], (x1 - x0) * pixel_bytes, y1 - y0);
    if (s.yuv()) {
        for (int plane = 1; plane <= 2; ++plane) {
            copy_rect(
                band.data[plane] +
                    static_cast<std::ptrdiff_t>((y0 - by0) / 2) * band.stride[plane] +
                    (x0 - bx0) / 2,
                band.stride[plane],
                out.data[plane] + static_cast<std::ptrdiff_t>(y0 / 2) * out.stride[plane] + x0 / 2,
                out.stride[plane], (x1 - x0) / 2, (y1 - y0) / 2);
        }
    }
    return {};
}

}  // namespace mocap::video
