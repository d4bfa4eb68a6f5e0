// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Image: an owned RGBA8 picture, rows top-down, 4 bytes per pixel, sRGB-encoded colour and
// straight alpha. ImageView: a non-owning window on one (what renderers fill and sinks read).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace mocap::core {

// A rectangle of pixels, [x0, x1) x [y0, y1), in an image's coordinates (rows top-down).
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
    bool operator==(const PixelRect&) const = default;
};

// The smallest rectangle holding both (an empty one adds nothing).
inline PixelRect Union(const PixelRect& a, const PixelRect& b) {
    if (a.empty()) return b;
    if (b.empty()) return a;
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

struct ImageView {
    const std::uint8_t* pixels = nullptr;  // top-down rows
    int width = 0;
    int height = 0;
    int stride = 0;  // bytes from one row to the next (>= 4 * width)

    const std::uint8_t* row(int y) const { return pixels + static_cast<std::size_t>(y) * stride; }
};

class Image {
  public:
    Image() = default;
    Image(int width, int height)
        : width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height * 4) {}

    int width() const { return width_; }
    int height() const { return height_; }
    std::uint8_t* data() { return pixels_.data(); }
    const std::uint8_t* data() const { return pixels_.data(); }
    std::size_t size_bytes() const { return pixels_.size(); }
    ImageView view() const { return {pixels_.data(), width_, height_, width_ * 4}; }
    // Makes it width x height, its pixels undefined. Reuses its memory, unless the new size is
    // under a quarter of it (then gives that back): an image refilled every frame at varying
    // sizes allocates only when it grows.
    void Resize(int width, int height) {
        const std::size_t bytes = static_cast<std::size_t>(width) * height * 4;
        if (bytes < pixels_.capacity() / 4) {
            std::vector<std::uint8_t>(bytes).swap(pixels_);
        } else {
            pixels_.resize(bytes);
        }
        width_ = width;
        height_ = height;
    }

  private:
    int width_ = 0;
    int height_ = 0;
    std::vector<std::uint8_t> pixels_;
};

// Linear-light RGBA floats, rows top-down (what float formats such as OpenEXR store).
struct FloatImageView {
    const float* pixels = nullptr;  // width * height * 4, no padding
    int width = 0;
    int height = 0;
};

class FloatImage {
  public:
    FloatImage() = default;
    FloatImage(int width, int height)
        : width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height * 4) {}
    int width() const { return width_; }
    int height() const { return height_; }
    float* data() { return pixels_.data(); }
    const float* data() const { return pixels_.data(); }
    std::size_t size_bytes() const { return pixels_.size() * sizeof(float); }
    FloatImageView view() const { return {pixels_.data(), width_, height_}; }

  private:
    int width_ = 0;
    int height_ = 0;
    std::vector<float> pixels_;
};

}  // namespace mocap::core
