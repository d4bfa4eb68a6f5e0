// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// FrameConverter: a conversion of only the changed rectangle gives the planes a whole-frame
// conversion gives, byte for byte, for any rectangle; and the whole-frame colours are BT.709
// limited range within one code value of the standard's formulas.
#include "video/frame_converter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace mocap::video {
namespace {

// Planes for a width x height frame in `format`, owned.
struct OwnedPlanes {
    std::vector<std::uint8_t> y, cb, cr;
    Planes planes;
    OwnedPlanes(int width, int height, PlaneFormat format) {
        if (format == PlaneFormat::kBgr0) {
            y.assign(static_cast<std::size_t>(width) * height * 4, 0);
            planes.data[0] = y.data();
            planes.stride[0] = width * 4;
            return;
        }
        y.assign(static_cast<std::size_t>(width) * height, 0);
        cb.assign(static_cast<std::size_t>(width / 2) * (height / 2), 0);
        cr = cb;
        planes.data[0] = y.data();
        planes.data[1] = cb.data();
        planes.data[2] = cr.data();
        planes.stride[0] = width;
        planes.stride[1] = planes.stride[2] = width / 2;
    }
    bool operator==(const OwnedPlanes& o) const { return y == o.y && cb == o.cb && cr == o.cr; }
};

// Sets the pixels of `rect` in `image` to noise with some flat runs (edges and plateaus, as a
// rendered frame has).
void Scribble(const core::PixelRect& rect, std::mt19937* random, core::Image* image) {
    std::uniform_int_distribution<int> byte(0, 255), run(1, 12);
    for (int y = rect.y0; y < rect.y1; ++y) {
        int left = 0;
        std::uint8_t colour[3] = {0, 0, 0};
        for (int x = rect.x0; x < rect.x1; ++x, --left) {
            if (left <= 0) {
                left = run(*random);
                for (std::uint8_t& c : colour) c = static_cast<std::uint8_t>(byte(*random));
            }
            std::uint8_t* p =
                image->data() + (static_cast<std::size_t>(y) * image->width() + x) * 4;
            p[0] = colour[0];
            p[1] = colour[1];
            p[2] = colour[2];
            p[3] = 255;
        }
    }
}

// A random rectangle inside width x height: small ones, thin ones, ones touching the edges.
core::PixelRect RandomRect(int width, int height, std::mt19937* random) {
    std::uniform_int_distribution<int> kind(0, 3);
    auto span = [&](int size, int max_length) {
        const int length = std::uniform_int_distribution<int>(1, max_length)(*random);
        const int start = std::uniform_int_distribution<int>(0, size - length)(*random);
        return std::pair{start, start + length};
    };
    const int k = kind(*random);
    const int max_w = k == 0 ? 3 : k == 1 ? width : width / 3;
    const int max_h = k == 0 ? 3 : k == 2 ? height : height / 3;
    auto [x0, x1] = span(width, max_w);
    auto [y0, y1] = span(height, max_h);
    if (k == 3) y0 = 0;  // touches the top edge
    return {x0, y0, x1, y1};
}

void ExpectChangedEqualsWhole(int width, int height, PlaneFormat format, unsigned seed) {
    std::mt19937 random(seed);
    auto partial = FrameConverter::Create(width, height, format);
    auto whole = FrameConverter::Create(width, height, format);
    ASSERT_TRUE(partial && whole);
    core::Image frame(width, height);
    Scribble({0, 0, width, height}, &random, &frame);
    OwnedPlanes kept(width, height, format), fresh(width, height, format);
    ASSERT_TRUE((*partial)->Convert(frame.view(), kept.planes));
    for (int i = 0; i < 60; ++i) {
        const core::PixelRect rect = RandomRect(width, height, &random);
        Scribble(rect, &random, &frame);
        ASSERT_TRUE((*partial)->ConvertChanged(frame.view(), rect, kept.planes));
        ASSERT_TRUE((*whole)->Convert(frame.view(), fresh.planes));
        ASSERT_TRUE(kept == fresh)
            << width << "x" << height << " step " << i << ": changed [" << rect.x0 << ", "
            << rect.x1 << ") x [" << rect.y0 << ", " << rect.y1 << ")";
    }
}

TEST(FrameConverter, ChangedRectangleEqualsWholeFrameYuv) {
    ExpectChangedEqualsWhole(1280, 720, PlaneFormat::kYuv420Bt709, 1);
    ExpectChangedEqualsWhole(322, 182, PlaneFormat::kYuv420Bt709, 2);
    ExpectChangedEqualsWhole(64, 34, PlaneFormat::kYuv420Bt709, 3);
}

TEST(FrameConverter, ChangedRectangleEqualsWholeFrameBgr0) {
    ExpectChangedEqualsWhole(321, 181, PlaneFormat::kBgr0, 4);
}

// A rectangle reaching past the frame is clipped to it; one wholly outside changes nothing.
TEST(FrameConverter, ChangedRectangleIsClippedToTheFrame) {
    const int w = 96, h = 64;
    std::mt19937 random(5);
    auto partial = FrameConverter::Create(w, h, PlaneFormat::kYuv420Bt709);
    auto whole = FrameConverter::Create(w, h, PlaneFormat::kYuv420Bt709);
    ASSERT_TRUE(partial && whole);
    core::Image frame(w, h);
    Scribble({0, 0, w, h}, &random, &frame);
    OwnedPlanes kept(w, h, PlaneFormat::kYuv420Bt709), fresh(w, h, PlaneFormat::kYuv420Bt709);
    ASSERT_TRUE((*partial)->Convert(frame.view(), kept.planes));
    Scribble({70, 0, w, 20}, &random, &frame);
    ASSERT_TRUE((*partial)->ConvertChanged(frame.view(), {70, -8, w + 40, 20}, kept.planes));
    ASSERT_TRUE((*partial)->ConvertChanged(frame.view(), {w + 1, 0, w + 9, h}, kept.planes));
    ASSERT_TRUE((*whole)->Convert(frame.view(), fresh.planes));
    EXPECT_TRUE(kept == fresh);
}

// The standard's own numbers (ITU-R BT.709, 8-bit limited range): Kr 0.2126, Kb 0.0722;
// Y' 16..235, Cb and Cr 16..240 around 128. On flat colours, where chroma subsampling and its
// filter have nothing to mix.
TEST(FrameConverter, FlatColoursAreBt709LimitedRange) {
    const int w = 32, h = 16;
    auto converter = FrameConverter::Create(w, h, PlaneFormat::kYuv420Bt709);
    ASSERT_TRUE(converter);
    const int colours[][3] = {{0, 0, 0},      {255, 255, 255}, {255, 0, 0},
                              {0, 255, 0},    {0, 0, 255},     {128, 128, 128},
                              {230, 140, 90}, {52, 120, 200},  {250, 220, 60}};
    for (const auto& c : colours) {
        core::Image frame(w, h);
        for (int i = 0; i < w * h; ++i) {
            std::uint8_t* p = frame.data() + i * 4;
            p[0] = static_cast<std::uint8_t>(c[0]);
            p[1] = static_cast<std::uint8_t>(c[1]);
            p[2] = static_cast<std::uint8_t>(c[2]);
            p[3] = 255;
        }
        OwnedPlanes out(w, h, PlaneFormat::kYuv420Bt709);
        ASSERT_TRUE((*converter)->Convert(frame.view(), out.planes));
        const double r = c[0] / 255.0, g = c[1] / 255.0, b = c[2] / 255.0;
        const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        const double cb = (b - y) / 1.8556, cr = (r - y) / 1.5748;
        const double want[3] = {16 + 219 * y, 128 + 224 * cb, 128 + 224 * cr};
        const std::uint8_t got[3] = {out.y[5 * w + 7], out.cb[3 * (w / 2) + 4],
                                     out.cr[3 * (w / 2) + 4]};
        for (int k = 0; k < 3; ++k) {
            EXPECT_LE(std::abs(got[k] - want[k]), 1.0)
                << "rgb " << c[0] << "," << c[1] << "," << c[2] << " plane " << k << ": "
                << int(got[k]) << ", expected " << want[k];
        }
    }
}

}  // namespace
}  // namespace mocap::video
