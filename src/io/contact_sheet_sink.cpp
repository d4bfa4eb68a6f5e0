// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/contact_sheet_sink.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <filesystem>

#include "io/image_backend.h"
#include "io/image_file.h"

namespace mocap::io {

core::Expected<std::unique_ptr<ContactSheetSink>> ContactSheetSink::Create(
    std::string path, int columns, int rows, int tile_width, int tile_height,
    std::vector<std::string> captions) {
    if (columns < 1 || rows < 1 || columns > kMaxTilesPerSide || rows > kMaxTilesPerSide) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("contact sheet {}x{} is outside 1..{} columns and rows",
                                       columns, rows, kMaxTilesPerSide));
    }
    std::unique_ptr<ContactSheetSink> sink(new ContactSheetSink);
    sink->gap_ = std::max(2, tile_width / 160);
    const long long width =
        static_cast<long long>(columns) * tile_width + (columns + 1) * sink->gap_;
    const long long height = static_cast<long long>(rows) * tile_height + (rows + 1) * sink->gap_;
    if (width > kMaxSheetSide || height > kMaxSheetSide) {
        return core::Error(
            core::ErrorKind::kUsage,
            fmt::format("a {}x{} contact sheet of {}x{} frames is {}x{} pixels "
                        "(expected at most {} per side; lower the frame width or height)",
                        columns, rows, tile_width, tile_height, width, height, kMaxSheetSide));
    }
    sink->path_ = std::move(path);
    sink->columns_ = columns;
    sink->rows_ = rows;
    sink->tile_width_ = tile_width;
    sink->tile_height_ = tile_height;
    sink->captions_ = std::move(captions);
    sink->sheet_ = core::Image(static_cast<int>(width), static_cast<int>(height));
    std::uint8_t* p = sink->sheet_.data();
    for (std::size_t i = 0; i < sink->sheet_.size_bytes(); i += 4) {
        p[i] = p[i + 1] = p[i + 2] = 38;  // a dark grey background between tiles
        p[i + 3] = 255;
    }
    return sink;
}

core::Expected<void> ContactSheetSink::Write(const Frame& frame) {
    if (written_ >= columns_ * rows_) {
        return core::Error(core::ErrorKind::kInternal, "more frames than contact sheet tiles");
    }
    const core::ImageView& tile = frame.rgba;
    const int column = written_ % columns_, row = written_ / columns_;
    const int x0 = gap_ + column * (tile_width_ + gap_), y0 = gap_ + row * (tile_height_ + gap_);
    const int rows_copied = std::min(tile.height, tile_height_);
    const std::size_t bytes = static_cast<std::size_t>(std::min(tile.width, tile_width_)) * 4;
    for (int y = 0; y < rows_copied; ++y) {
        std::memcpy(sheet_.data() + (static_cast<std::size_t>(y0 + y) * sheet_.width() + x0) * 4,
                    tile.row(y), bytes);
    }
    ++written_;
    return {};
}

core::Expected<void> ContactSheetSink::Finish() {
    MOCAP_ASSIGN_OR_RETURN(const ImageBackend* backend, GetImageBackend());
    const int size = std::clamp(tile_height_ / 14, 10, 48);
    for (int i = 0; i < written_ && i < static_cast<int>(captions_.size()); ++i) {
        const int column = i % columns_, row = i / columns_;
        const int x = gap_ + column * (tile_width_ + gap_) + size / 2;
        const int y = gap_ + row * (tile_height_ + gap_) + tile_height_ - size / 2;
        MOCAP_TRY(backend->draw_label(&sheet_, x, y, captions_[i], size, false));
    }
    MOCAP_TRY(WriteImage(path_, sheet_.view()));
    std::error_code ec;
    bytes_ = std::filesystem::file_size(path_, ec);
    return {};
}

std::string ContactSheetSink::Describe() const {
    return fmt::format("contact sheet {} ({}x{} tiles of {}x{}, {}x{} pixels)", path_, columns_,
                       rows_, tile_width_, tile_height_, sheet_.width(), sheet_.height());
}

}  // namespace mocap::io
