// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// FrameConverter: rendered sRGB RGBA8 frames into an encoder's planes, with swscale:
//  - kYuv420Bt709: Y'CbCr 4:2:0, BT.709 matrix, limited range (H.264, VP9);
//  - kBgr0: packed BGR0 bytes (FFV1 lossless), pixel for pixel.
// A whole frame (Convert), or only what a changed rectangle reaches (ConvertChanged): the
// planes then keep the previous frame's conversion elsewhere, and the result equals a
// whole-frame conversion byte for byte. swscale's vertical chroma filter reaches past a pair
// of rows, so the rows converted are widened by kChromaReach and computed from a band with
// kFilterMargin more rows on each side, of which only the inner rows are kept.
#pragma once

#include <cstdint>
#include <memory>

#include "core/expected.h"
#include "core/image.h"

namespace mocap::video {

enum class PlaneFormat { kYuv420Bt709, kBgr0 };

// Where the converted frame goes: up to three planes (Y, Cb, Cr; or one packed plane), each
// with its stride in bytes. Borrowed; the caller owns the memory (an AVFrame's buffers).
struct Planes {
    std::uint8_t* data[3] = {nullptr, nullptr, nullptr};
    int stride[3] = {0, 0, 0};
};

class FrameConverter {
  public:
    // In luma rows: how far a changed row reaches into the neighbouring chroma rows (swscale's
    // 4:2:0 vertical filter: measured 1), and the rows of context the band needs beyond the
    // rows it keeps (measured 2; 4 kept). The tests fail with no reach or no margin.
    static constexpr int kChromaReach = 1;
    static constexpr int kFilterMargin = 4;

    // For frames of width x height pixels (even for kYuv420Bt709). Fails (kOutput) when
    // swscale cannot make the conversion.
    static core::Expected<std::unique_ptr<FrameConverter>> Create(int width, int height,
                                                                  PlaneFormat format);
    ~FrameConverter();

    // Converts all of `frame` (width x height) into `out`.
    core::Expected<void> Convert(const core::ImageView& frame, const Planes& out);
    // `frame` differs from the frame last converted into `out` only inside `changed` (clipped
    // to the frame): converts just the pixels of `out` that this can change. `frame` must be
    // complete (the whole frame valid), since the margins read its unchanged pixels.
    core::Expected<void> ConvertChanged(const core::ImageView& frame,
                                        const core::PixelRect& changed, const Planes& out);

  private:
    struct State;
    explicit FrameConverter(std::unique_ptr<State> state);
    std::unique_ptr<State> state_;
};

}  // namespace mocap::video
