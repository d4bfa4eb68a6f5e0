// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ContactSheetSink: lays frames out in one image, `columns` x `rows` tiles of the frame size, in
// the order written (left to right, top to bottom), each labelled with its caption at the
// bottom left; Finish() draws the labels and writes the sheet through OpenImageIO (atomically,
// like every image). Holds the one sheet in memory; unfilled tiles stay the background grey.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/frame_sink.h"

namespace mocap::io {

class ContactSheetSink final : public FrameSink {
  public:
    // `captions[i]` labels the i-th frame written; sheets wider or taller than kMaxSheetSide
    // are refused (kUsage).
    static core::Expected<std::unique_ptr<ContactSheetSink>> Create(
        std::string path, int columns, int rows, int tile_width, int tile_height,
        std::vector<std::string> captions);

    core::Expected<void> Write(const Frame& frame) override;
    core::Expected<void> Finish() override;
    std::uint64_t bytes_written() const override { return bytes_; }
    std::string Describe() const override;

    static constexpr int kMaxSheetSide = 16384;  // pixels
    static constexpr int kMaxTilesPerSide = 64;  // columns, and rows

  private:
    ContactSheetSink() = default;
    std::string path_;
    int columns_ = 1, rows_ = 1, tile_width_ = 0, tile_height_ = 0, gap_ = 0;
    std::vector<std::string> captions_;
    core::Image sheet_;
    int written_ = 0;
    std::uint64_t bytes_ = 0;
};

}  // namespace mocap::io
