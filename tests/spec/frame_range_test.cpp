// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/frame_range.h"

#include <gtest/gtest.h>

namespace mocap::spec {
namespace {

TEST(ParseFrameRange, Validity) {
    for (const char* bad : {"", "a:b", "5:5", "7:3", "-1:4", "1:x", "1:2:3", "1.5:3"}) {
        auto r = ParseFrameRange(bad);
        EXPECT_FALSE(r) << bad;
        if (!r) {
            EXPECT_EQ(r.error().kind(), core::ErrorKind::kUsage);
        }
    }
}

TEST(ParseFrameRange, HalfOpenForms) {
    auto r = ParseFrameRange("10:20");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->begin, 10);
    EXPECT_EQ(r->end, 20);
    auto open_end = ParseFrameRange("5:");
    ASSERT_TRUE(open_end);
    EXPECT_EQ(open_end->Resolve(8)->end, 8);
    auto open_start = ParseFrameRange(":3");
    ASSERT_TRUE(open_start);
    EXPECT_EQ(open_start->begin, 0);
    auto single = ParseFrameRange("4");
    ASSERT_TRUE(single);
    EXPECT_EQ(single->end, 5);
}

TEST(FrameRange, ResolveRejectsFramesPastTheEnd) {
    EXPECT_TRUE((FrameRange{0, 10}.Resolve(10)));
    EXPECT_FALSE((FrameRange{0, 11}.Resolve(10)));
    EXPECT_FALSE((FrameRange{10, FrameRange::kToEnd}.Resolve(10)));
}

}  // namespace
}  // namespace mocap::spec
