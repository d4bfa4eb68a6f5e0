// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/image.h"

#include <gtest/gtest.h>

namespace mocap::core {
namespace {

// An image refilled at varying sizes (a render thread's slot, one changed rectangle a frame)
// keeps its memory while the sizes stay within a factor of four, and gives it back below that.
TEST(Image, ResizeReusesItsMemoryAndGivesBackWhatItNoLongerNeeds) {
    Image image(100, 100);
    const std::uint8_t* first = image.data();
    image.Resize(60, 50);  // 30% of the pixels: kept
    EXPECT_EQ(image.width(), 60);
    EXPECT_EQ(image.height(), 50);
    EXPECT_EQ(image.size_bytes(), 60u * 50 * 4);
    EXPECT_EQ(image.data(), first);
    EXPECT_EQ(image.view().stride, 60 * 4);
    image.Resize(100, 100);  // back to the size it had: no new memory
    EXPECT_EQ(image.data(), first);
    image.Resize(10, 10);  // 1%: given back
    EXPECT_EQ(image.size_bytes(), 10u * 10 * 4);
    image.Resize(0, 0);
    EXPECT_EQ(image.size_bytes(), 0u);
    EXPECT_EQ(image.view().width, 0);
}

}  // namespace
}  // namespace mocap::core
