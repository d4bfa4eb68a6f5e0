// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// VideoSink and ConcatVideos on synthetic frames (no GL): what was written is decoded
// independently (decode_video.h) and checked as a player would see it.
#include "video/video_sink.h"

#include <gtest/gtest.h>
#include <malloc.h>
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <filesystem>

#include "decode_video.h"
#include "test_support.h"
#include "video/concat.h"
#include "video/ffmpeg_log.h"

namespace mocap::video {
namespace {

namespace fs = std::filesystem;
using testing::DecodeVideo;
using testing::ScratchDir;

// Frame k: a smooth gradient with a bright square moving right, so frames differ and compress
// like rendered ones.
core::Image TestFrame(int k, int width, int height) {
    core::Image image(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = image.data() + (static_cast<std::size_t>(y) * width + x) * 4;
            const bool square = x >= 4 * k && x < 4 * k + 24 && y >= 20 && y < 44;
            p[0] = square ? 240 : static_cast<std::uint8_t>(40 + 150 * x / width);
            p[1] = square ? 200 : static_cast<std::uint8_t>(60 + 120 * y / height);
            p[2] = square ? 40 : static_cast<std::uint8_t>(180 - k);
            p[3] = 255;
        }
    }
    return image;
}

core::Expected<void> WriteVideo(const std::string& path, const VideoSettings& settings, int first,
                                int count) {
    MOCAP_ASSIGN_OR_RETURN(auto sink, VideoSink::Open(path, settings));
    for (int k = first; k < first + count; ++k) {
        const core::Image image = TestFrame(k, settings.width, settings.height);
        io::Frame frame;
        frame.number = k;
        frame.rgba = image.view();
        MOCAP_TRY(sink->Write(frame));
    }
    return sink->Finish();
}

VideoSettings Small(bool lossless = false) {
    VideoSettings s;
    s.width = 160;
    s.height = 96;
    s.fps = 30;
    s.lossless = lossless;
    return s;
}

void ExpectUsage(const core::Expected<void>& valid, const std::string& fragment) {
    ::mocap::testing::ExpectDomainError(valid, fragment);
}

// One block per way the settings are wrong for a path: the message names the quantity and the
// value, and no command-line flag (the same values come from scene files).
TEST(VideoSettings, Validate) {
    auto with = [](auto change) {
        VideoSettings settings = Small();
        change(settings);
        return settings;
    };
    {
        ExpectUsage(with([](VideoSettings& v) { v.crf = 60; }).Validate("a.mp4"),
                    "crf 60 is outside 0..51 for H.264");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.crf = 64; }).Validate("a.webm"),
                    "crf 64 is outside 0..63 for VP9");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.crf = -1; }).Validate("a.mkv"),
                    "crf -1 is outside 0..51");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.preset = "ludicrous"; }).Validate("a.mp4"),
                    "preset ludicrous is unknown (expected ultrafast, superfast, veryfast, "
                    "faster, fast, medium, slow, slower or veryslow)");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.lossless = true; }).Validate("a.mp4"),
                    "lossless writes FFV1, which needs a .mkv file");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.width = 161; }).Validate("a.mp4"),
                    "161x96: libx264 yuv420p needs an even width and height");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.height = 95; }).Validate("a.webm"),
                    "160x95: libvpx-vp9 yuv420p needs an even width and height");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.width = 0; }).Validate("a.mp4"),
                    "video size 0x96 is empty");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.fps = 0; }).Validate("a.mp4"),
                    "frame rate 0 fps is outside 0..1000");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.fps = std::nan(""); }).Validate("a.mp4"),
                    "frame rate nan fps is outside");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.gop_frames = -1; }).Validate("a.mp4"),
                    "gop -1 frames is outside 0..100000");
    }
    {
        ExpectUsage(
            with([](VideoSettings& v) { v.gop_frames = kMaxGopFrames + 1; }).Validate("a.mp4"),
            "gop 100001 frames is outside");
    }
    {
        ExpectUsage(with([](VideoSettings& v) { v.threads = -1; }).Validate("a.mp4"),
                    "encoder threads -1 is outside 0..64");
    }
    {
        ExpectUsage(
            with([](VideoSettings& v) { v.threads = kMaxEncoderThreads + 1; }).Validate("a.mp4"),
            "encoder threads 65 is outside 0..64");
    }
    // Valid: the bounds; lossless ignores crf, preset and odd sizes; VP9 takes crf up to 63.
    EXPECT_TRUE(Small().Validate("a.mp4"));
    EXPECT_TRUE(with([](VideoSettings& v) {
                    v.crf = kMaxCrf;
                    v.gop_frames = kMaxGopFrames;
                    v.threads = kMaxEncoderThreads;
                }).Validate("a.webm"));
    EXPECT_TRUE(with([](VideoSettings& v) {
                    v.lossless = true;
                    v.width = 161;
                    v.crf = 99;
                    v.preset = "ludicrous";
                }).Validate("a.MKV"));
}

TEST(VideoSettings, SingleChecks) {
    EXPECT_TRUE(CheckCrf(0, false));
    EXPECT_TRUE(CheckCrf(51, false));
    ExpectUsage(CheckCrf(52, false), "crf 52 is outside 0..51 for H.264");
    EXPECT_TRUE(CheckCrf(kMaxCrf, true));
    ExpectUsage(CheckCrf(kMaxCrf + 1, true), "crf 64 is outside 0..63 for VP9");
    EXPECT_TRUE(CheckPreset("veryslow"));
    ExpectUsage(CheckPreset(""), "preset  is unknown");
    ExpectUsage(CheckPreset("Fast"), "preset Fast is unknown");
    EXPECT_TRUE(CheckLossless(false, "a.mp4"));
    EXPECT_TRUE(CheckLossless(true, "out/a.mkv"));
    ExpectUsage(CheckLossless(true, "a.webm"), "needs a .mkv file");
    EXPECT_TRUE(IsVp9Path("a.webm"));
    EXPECT_TRUE(IsVp9Path("dir.x/A.WEBM"));
    EXPECT_FALSE(IsVp9Path("a.mp4"));
    EXPECT_FALSE(IsVp9Path("webm"));
}

TEST(VideoSink, H264Mp4IsTaggedTimedAndCloseToTheFrames) {
    ConfigureFfmpegLog(false);
    const std::string dir = ScratchDir("video_h264");
    const std::string path = dir + "/clip.mp4";
    ASSERT_TRUE(WriteVideo(path, Small(), 0, 30));
    const auto v = DecodeVideo(path);
    ASSERT_EQ(v.error, "");
    EXPECT_EQ(v.codec, "h264");
    EXPECT_EQ(v.width, 160);
    EXPECT_EQ(v.height, 96);
    EXPECT_TRUE(testing::IsBt709Yuv420pLimited(v));
    EXPECT_DOUBLE_EQ(v.frame_rate, 30.0);
    ASSERT_EQ(v.frames.size(), 30u);
    EXPECT_NEAR(v.duration_s, 1.0, 1e-6);
    for (int k = 0; k < 30; ++k) {
        EXPECT_NEAR(v.pts_s[k], k / 30.0, 1e-9) << "frame " << k;
        // CRF 20 on a tiny frame of saturated edges and 4:2:0 chroma: about 34 dB measured.
        EXPECT_GT(testing::Psnr(v.frames[k], TestFrame(k, 160, 96)), 32.0) << "frame " << k;
    }
    EXPECT_TRUE(v.key_frame[0]);
    // +faststart: the index (moov) comes before the media data (mdat).
    const std::string bytes = testing::Slurp(path);
    EXPECT_LT(bytes.find("moov"), bytes.find("mdat"));
}

TEST(VideoSink, LosslessMkvDecodesToTheExactFrames) {
    const std::string dir = ScratchDir("video_lossless");
    const std::string path = dir + "/clip.mkv";
    VideoSettings settings = Small(true);
    settings.width = 161;  // lossless RGB has no even-size rule
    ASSERT_TRUE(WriteVideo(path, settings, 0, 12));
    const auto v = DecodeVideo(path);
    ASSERT_EQ(v.error, "");
    EXPECT_EQ(v.codec, "ffv1");
    EXPECT_EQ(v.matrix, "gbr");  // RGB, no matrix
    ASSERT_EQ(v.frames.size(), 12u);
    for (int k = 0; k < 12; ++k) {
        EXPECT_TRUE(testing::SameRgb(v.frames[k], TestFrame(k, 161, 96))) << "frame " << k;
        EXPECT_TRUE(v.key_frame[k]);
    }
}

TEST(VideoSink, Vp9WebmIsTagged) {
    const std::string dir = ScratchDir("video_vp9");
    const std::string path = dir + "/clip.webm";
    ASSERT_TRUE(WriteVideo(path, Small(), 0, 10));
    const auto v = DecodeVideo(path);
    ASSERT_EQ(v.error, "");
    EXPECT_EQ(v.codec, "vp9");
    EXPECT_TRUE(testing::IsBt709Yuv420pLimited(v));
    ASSERT_EQ(v.frames.size(), 10u);
    EXPECT_GT(testing::Psnr(v.frames[5], TestFrame(5, 160, 96)), 30.0);
}

// glibc's malloc fills what it hands out and takes back with one byte while this lives.
// libx264 reads memory of its own that it never wrote (at 160x96: its bytes changed with what
// earlier encodes in the same process had left on the heap, while every byte of the pictures
// it was given was the same; with the fill they never did), so two encodes compared byte for
// byte in one process need the same heap contents under them.
struct SameHeapContents {
    SameHeapContents() { mallopt(M_PERTURB, 0x5a); }
    ~SameHeapContents() { mallopt(M_PERTURB, 0); }
};

TEST(VideoSink, SameFramesGiveTheSameBytes) {
    const SameHeapContents same_heap;
    const std::string dir = ScratchDir("video_deterministic");
    ASSERT_TRUE(WriteVideo(dir + "/a.mp4", Small(), 0, 20));
    ASSERT_TRUE(WriteVideo(dir + "/b.mp4", Small(), 0, 20));
    EXPECT_EQ(testing::Slurp(dir + "/a.mp4"), testing::Slurp(dir + "/b.mp4"));
}

// Frame k of a still background with a square moving right: `changed_only` keeps just the
// pixels that differ from frame k - 1 (the union of the square's two places) and fills the rest
// with garbage, as a renderer's partial readback leaves a reused buffer.
core::Image MovingSquare(int k, int width, int height, bool changed_only,
                         core::PixelRect* changed) {
    core::Image image(width, height);
    *changed = core::Union({4 * k, 20, 4 * k + 24, 44}, {4 * k - 4, 20, 4 * k + 20, 44});
    if (k == 0) *changed = {0, 0, width, height};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = image.data() + (static_cast<std::size_t>(y) * width + x) * 4;
            const bool inside =
                x >= changed->x0 && x < changed->x1 && y >= changed->y0 && y < changed->y1;
            const bool square = x >= 4 * k && x < 4 * k + 24 && y >= 20 && y < 44;
            p[0] = square ? 240 : static_cast<std::uint8_t>(40 + 150 * x / width);
            p[1] = square ? 200 : static_cast<std::uint8_t>(60 + 120 * y / height);
            p[2] = square ? 40 : 120;
            p[3] = 255;
            if (changed_only && !inside) p[0] = p[1] = p[2] = 0x55;
        }
    }
    return image;
}

core::Expected<void> WriteMovingSquare(const std::string& path, const VideoSettings& settings,
                                       bool changes) {
    MOCAP_ASSIGN_OR_RETURN(auto sink, VideoSink::Open(path, settings));
    for (int k = 0; k < 24; ++k) {
        core::PixelRect changed;
        const core::Image image =
            MovingSquare(k, settings.width, settings.height, changes, &changed);
        io::Frame frame;
        frame.number = k;
        frame.rgba = image.view();
        if (changes) {  // the changed rectangle alone, as a renderer reads it back
            frame.changed = changed;
            frame.rgba.pixels +=
                (static_cast<std::size_t>(changed.y0) * settings.width + changed.x0) * 4;
            frame.rgba.width = changed.width();
            frame.rgba.height = changed.height();
        }
        MOCAP_TRY(sink->Write(frame));
    }
    return sink->Finish();
}

// Frames that bring only what changed give the file that whole frames give, byte for byte.
TEST(VideoSink, ChangedRegionsGiveTheSameFileAsWholeFrames) {
    const SameHeapContents same_heap;
    const std::string dir = ScratchDir("video_changes");
    for (const bool lossless : {false, true}) {
        const std::string ext = lossless ? ".mkv" : ".mp4";
        ASSERT_TRUE(WriteMovingSquare(dir + "/whole" + ext, Small(lossless), false));
        ASSERT_TRUE(WriteMovingSquare(dir + "/changes" + ext, Small(lossless), true));
        EXPECT_EQ(testing::Slurp(dir + "/whole" + ext), testing::Slurp(dir + "/changes" + ext))
            << ext;
    }
}

// A change with no whole frame before it has nothing to apply to.
TEST(VideoSink, AChangeWithNoWholeFrameBeforeItIsRefused) {
    const std::string dir = ScratchDir("video_change_first");
    auto sink = VideoSink::Open(dir + "/clip.mp4", Small());
    ASSERT_TRUE(sink);
    const core::Image image(8, 8);
    io::Frame frame;
    frame.rgba = image.view();
    frame.changed = core::PixelRect{0, 0, 8, 8};
    const auto written = (*sink)->Write(frame);
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error().kind(), core::ErrorKind::kInternal);
    EXPECT_NE(written.error().message().find("no whole frame before it"), std::string::npos);
}

// An empty change (the figure and its shadow off the frame, the rectangle clipped to nothing at
// an edge) brings no pixels, and the frame is the one before it.
TEST(VideoSink, AnEmptyChangeRepeatsThePreviousFrame) {
    const SameHeapContents same_heap;
    const std::string dir = ScratchDir("video_change_empty");
    for (const bool changes : {false, true}) {
        auto sink = VideoSink::Open(dir + (changes ? "/changes.mp4" : "/whole.mp4"), Small());
        ASSERT_TRUE(sink);
        const core::Image first = TestFrame(0, 160, 96);
        io::Frame frame;
        frame.rgba = first.view();
        if (changes) frame.changed = core::PixelRect{0, 0, 160, 96};  // the sink keeps it
        ASSERT_TRUE((*sink)->Write(frame));
        for (const core::PixelRect& r :
             {core::PixelRect{30, 96, 69, 96}, core::PixelRect{160, 40, 160, 50}}) {
            if (changes) {
                frame.rgba = core::ImageView{};
                frame.changed = r;
            }
            ASSERT_TRUE((*sink)->Write(frame));
        }
        ASSERT_TRUE((*sink)->Finish());
    }
    EXPECT_EQ(testing::Slurp(dir + "/whole.mp4"), testing::Slurp(dir + "/changes.mp4"));
}

// A change must bring its own rectangle's pixels, inside the frame.
TEST(VideoSink, AChangeOfTheWrongSizeOrOutsideTheFrameIsRefused) {
    const std::string dir = ScratchDir("video_change_size");
    auto sink = VideoSink::Open(dir + "/clip.mp4", Small());
    ASSERT_TRUE(sink);
    const core::Image whole(160, 96);
    io::Frame frame;
    frame.rgba = whole.view();
    ASSERT_TRUE((*sink)->Write(frame));
    const core::Image part(8, 8);
    for (const core::PixelRect& r : {core::PixelRect{0, 0, 8, 9}, core::PixelRect{156, 0, 164, 8},
                                     core::PixelRect{4, -2, 12, 6}}) {
        frame.rgba = part.view();
        frame.changed = r;
        const auto written = (*sink)->Write(frame);
        ASSERT_FALSE(written) << r.x0 << "," << r.y0;
        EXPECT_EQ(written.error().kind(), core::ErrorKind::kInternal);
        EXPECT_NE(written.error().message().find("for a change of"), std::string::npos);
    }
}

TEST(VideoSink, BadSettingsAreUsageErrors) {
    const std::string dir = ScratchDir("video_bad");
    VideoSettings odd = Small();
    odd.width = 161;
    auto r = VideoSink::Open(dir + "/odd.mp4", odd);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind(), core::ErrorKind::kUsage);
    EXPECT_NE(r.error().message().find("even width and height"), std::string::npos);
    r = VideoSink::Open(dir + "/x.avi", Small());
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind(), core::ErrorKind::kUsage);
    r = VideoSink::Open(dir + "/x.mp4", Small(true));
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message().find(".mkv"), std::string::npos);
    VideoSettings preset = Small();
    preset.preset = "ludicrous";
    r = VideoSink::Open(dir + "/x.mp4", preset);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message().find("output '" + dir + "/x.mp4': preset ludicrous is unknown"),
              std::string::npos)
        << r.error().message();
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(VideoSink, UnwritableDirectoryIsAnOutputError) {
    auto r = VideoSink::Open("/nonexistent-dir/clip.mp4", Small());
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind(), core::ErrorKind::kOutput);
    EXPECT_NE(r.error().ToString().find("does not exist"), std::string::npos);
}

TEST(VideoSink, UnfinishedVideoLeavesNothingAndKeepsThePriorFile) {
    const std::string dir = ScratchDir("video_unfinished");
    const std::string path = dir + "/clip.mp4";
    { std::ofstream(path) << "previous"; }
    {
        auto sink = VideoSink::Open(path, Small());
        ASSERT_TRUE(sink);
        const core::Image image = TestFrame(0, 160, 96);
        io::Frame frame;
        frame.rgba = image.view();
        ASSERT_TRUE((*sink)->Write(frame));
        EXPECT_EQ(testing::TempFilesIn(dir).size(), 1u);
    }  // destroyed without Finish(): as on an error or an interrupt
    EXPECT_EQ(testing::Slurp(path), "previous");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

TEST(VideoSink, DiskFullIsAnErrorWithNoPartialFile) {
    const std::string dir = ScratchDir("video_disk_full");
    const std::string path = dir + "/clip.mkv";
    { std::ofstream(path) << "previous"; }
    VideoSettings settings = Small(true);
    settings.width = 320;
    settings.height = 240;
    // A file-size limit stands in for a full disk: writes past 64 KiB fail with EFBIG.
    auto written =
        testing::WithFileSizeLimit(64 * 1024, [&] { return WriteVideo(path, settings, 0, 40); });
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error().kind(), core::ErrorKind::kOutput);
    EXPECT_NE(written.error().message().find("too large"), std::string::npos)
        << written.error().ToString();
    EXPECT_EQ(testing::Slurp(path), "previous");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

TEST(Concat, LosslessPartsJoinToTheFullVideo) {
    const std::string dir = ScratchDir("concat_lossless");
    const VideoSettings settings = Small(true);
    ASSERT_TRUE(WriteVideo(dir + "/full.mkv", settings, 0, 25));
    ASSERT_TRUE(WriteVideo(dir + "/a.mkv", settings, 0, 10));
    ASSERT_TRUE(WriteVideo(dir + "/b.mkv", settings, 10, 7));
    ASSERT_TRUE(WriteVideo(dir + "/c.mkv", settings, 17, 8));
    const std::vector<std::string> parts = {dir + "/a.mkv", dir + "/b.mkv", dir + "/c.mkv"};
    auto joined = ConcatVideos(parts, dir + "/joined.mkv");
    ASSERT_TRUE(joined) << joined.error().ToString();
    EXPECT_EQ(joined->frames, 25);
    const auto full = DecodeVideo(dir + "/full.mkv");
    const auto v = DecodeVideo(dir + "/joined.mkv");
    ASSERT_EQ(v.frames.size(), 25u);
    for (int k = 0; k < 25; ++k) {
        EXPECT_TRUE(testing::SameRgb(v.frames[k], full.frames[k])) << "frame " << k;
        EXPECT_NEAR(v.pts_s[k], full.pts_s[k], 1e-9) << "frame " << k;
    }
    EXPECT_NEAR(v.duration_s, full.duration_s, 1e-3);
}

TEST(Concat, H264PartsJoinWithContinuousTimestamps) {
    const std::string dir = ScratchDir("concat_h264");
    const VideoSettings settings = Small();
    ASSERT_TRUE(WriteVideo(dir + "/a.mp4", settings, 0, 20));
    ASSERT_TRUE(WriteVideo(dir + "/b.mp4", settings, 20, 15));
    const std::vector<std::string> parts = {dir + "/a.mp4", dir + "/b.mp4"};
    ASSERT_TRUE(ConcatVideos(parts, dir + "/joined.mp4"));
    const auto v = DecodeVideo(dir + "/joined.mp4");
    ASSERT_EQ(v.error, "");
    ASSERT_EQ(v.frames.size(), 35u);
    EXPECT_NEAR(v.duration_s, 35 / 30.0, 1e-6);
    for (int k = 0; k < 35; ++k) {
        EXPECT_NEAR(v.pts_s[k], k / 30.0, 1e-9) << "frame " << k;
        EXPECT_GT(testing::Psnr(v.frames[k], TestFrame(k, 160, 96)), 32.0) << "frame " << k;
    }
    EXPECT_TRUE(v.key_frame[20]);  // the second part starts with its own key frame
}

TEST(Concat, MismatchedPartsAreRefusedNamingThePart) {
    const std::string dir = ScratchDir("concat_mismatch");
    VideoSettings other = Small();
    other.width = 128;
    ASSERT_TRUE(WriteVideo(dir + "/a.mp4", Small(), 0, 5));
    ASSERT_TRUE(WriteVideo(dir + "/b.mp4", other, 5, 5));
    const std::vector<std::string> parts = {dir + "/a.mp4", dir + "/b.mp4"};
    auto r = ConcatVideos(parts, dir + "/joined.mp4");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind(), core::ErrorKind::kInput);
    EXPECT_NE(r.error().ToString().find("b.mp4"), std::string::npos);
    EXPECT_NE(r.error().ToString().find("128x96"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir + "/joined.mp4"));
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
    // The output may not be one of the parts.
    r = ConcatVideos(parts, dir + "/a.mp4");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().kind(), core::ErrorKind::kOutput);
}

}  // namespace
}  // namespace mocap::video
