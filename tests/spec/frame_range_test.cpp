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

namespace mocap::spec {
namespace {

TEST(Chunk, ParsesKOfN) {
    auto c = ParseChunk("2/5");
    ASSERT_TRUE(c);
    EXPECT_EQ(c->index, 2);
    EXPECT_EQ(c->count, 5);
    for (const char* bad :
         {"0/3", "4/3", "1/0", "-1/3", "1/", "/3", "1", "a/b", "1/3/4", "1/100001"}) {
        EXPECT_FALSE(ParseChunk(bad)) << bad;
    }
}

// The parts are disjoint, in order, cover the range, and each starts on a GOP boundary counted
// from the range's start.
TEST(Chunk, PartsCoverTheRangeOnGopBoundaries) {
    for (int frames : {1, 59, 60, 61, 135, 1000}) {
        for (int gop : {1, 7, 60}) {
            for (int n : {1, 2, 3, 8, 40}) {
                const FrameRange range{10, 10 + frames};
                int next = range.begin;
                for (int k = 1; k <= n; ++k) {
                    const FrameRange part = ChunkFrames(range, gop, Chunk{k, n});
                    EXPECT_EQ(part.begin, next) << frames << " " << gop << " " << n << " " << k;
                    EXPECT_LE(part.begin, part.end);
                    if (part.begin < part.end) {
                        EXPECT_EQ((part.begin - range.begin) % gop, 0);
                    }
                    next = part.end;
                }
                EXPECT_EQ(next, range.end);
            }
        }
    }
    // 135 frames of 60-frame GOPs in 3 parts: one GOP each, the last short.
    EXPECT_EQ(ChunkFrames({0, 135}, 60, {3, 3}).begin, 120);
    EXPECT_EQ(ChunkFrames({0, 135}, 60, {3, 3}).end, 135);
    // More parts than GOPs: the first parts get one each, the last are empty.
    EXPECT_EQ(ChunkFrames({0, 135}, 60, {1, 9}).end, 60);
    EXPECT_EQ(ChunkFrames({0, 135}, 60, {9, 9}).begin, ChunkFrames({0, 135}, 60, {9, 9}).end);
}

}  // namespace
}  // namespace mocap::spec
