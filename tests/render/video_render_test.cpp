// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `render -o VIDEO` end to end: the real binary renders the demo throw (OSMesa) and encodes it;
// the file is decoded independently and checked against stills of the same frames, against
// itself rendered in parts, and under failure (interrupt, full disk, bad requests).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "decode_video.h"
#include "io/image_file.h"
#include "test_support.h"

extern char** environ;

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::DecodeVideo;
using testing::RunCli;
using testing::ScratchDir;
using testing::Slurp;

// The demo throw at 320x180 (or `width` wide).
std::string Throw(int width = 320) {
    std::string s = "render '";
    s += testing::DataDir();
    s += "/skeleton.asf' '";
    s += testing::DataDir();
    s += "/throw.amc' --height 180 --width ";
    s += std::to_string(width);
    return s;
}

core::Image Still(const std::string& dir, int frame) {
    const std::string png = dir + "/still_" + std::to_string(frame) + ".png";
    EXPECT_EQ(RunCli(Throw() + " -q --frame " + std::to_string(frame) + " -o '" + png + "'", dir)
                  .exit_code,
              0);
    auto image = io::ReadImage(png);
    EXPECT_TRUE(image);
    return image ? std::move(*image) : core::Image();
}

TEST(VideoRender, LosslessFramesAreTheRenderedStills) {
    const std::string dir = ScratchDir("video_render_lossless");
    const auto r = RunCli(Throw() + " -q --frames 0:12 --lossless -o clip.mkv", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto v = DecodeVideo(dir + "/clip.mkv");
    ASSERT_EQ(v.error, "");
    ASSERT_EQ(v.frames.size(), 12u);
    for (int k : {0, 5, 11})
        EXPECT_TRUE(testing::SameRgb(v.frames[k], Still(dir, k))) << "frame " << k;
}

TEST(VideoRender, H264MatchesTheRequestAndTheStills) {
    const std::string dir = ScratchDir("video_render_h264");
    // 0.5x speed at 30 fps: the 135-frame demo becomes 269 frames; render the first 60.
    const auto r = RunCli(Throw() + " -q --speed 0.5 --frames 0:60 --fps 30 -o clip.mp4", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto v = DecodeVideo(dir + "/clip.mp4");
    ASSERT_EQ(v.error, "");
    EXPECT_EQ(v.codec, "h264");
    EXPECT_EQ(v.width, 320);
    EXPECT_EQ(v.height, 180);
    EXPECT_TRUE(testing::IsBt709Yuv420pLimited(v));
    ASSERT_EQ(v.frames.size(), 60u);
    EXPECT_NEAR(v.duration_s, 2.0, 1e-6);
    for (int k = 0; k < 60; ++k) ASSERT_NEAR(v.pts_s[k], k / 30.0, 1e-9) << "frame " << k;
    // Measured 38.9-41.9 dB on these frames at CRF 20 (320x180, 4:2:0 chroma on thin limbs).
    const std::string warped = " --speed 0.5";
    for (int k : {0, 30, 59}) {
        const std::string png = dir + "/still.png";
        ASSERT_EQ(
            RunCli(Throw() + warped + " -q --frame " + std::to_string(k) + " -o still.png", dir)
                .exit_code,
            0);
        auto still = io::ReadImage(png);
        ASSERT_TRUE(still);
        EXPECT_GT(testing::Psnr(v.frames[k], *still), 35.0) << "frame " << k;
    }
}

TEST(VideoRender, PartsJoinedWithConcatEqualTheFullRender) {
    const std::string dir = ScratchDir("video_render_concat");
    for (const char* part : {"0:17", "17:40", "40:"}) {
        const std::string name = std::string("part_") + part[0] + part[1] + ".mkv";
        ASSERT_EQ(
            RunCli(Throw() + " -q --lossless --frames " + part + " -o " + name, dir).exit_code, 0);
    }
    ASSERT_EQ(RunCli(Throw() + " -q --lossless -o full.mkv", dir).exit_code, 0);
    const auto joined = RunCli("concat part_0:.mkv part_17.mkv part_40.mkv -o joined.mkv", dir);
    ASSERT_EQ(joined.exit_code, 0) << joined.err;
    const auto full = DecodeVideo(dir + "/full.mkv");
    const auto v = DecodeVideo(dir + "/joined.mkv");
    ASSERT_EQ(full.frames.size(), 135u);
    ASSERT_EQ(v.frames.size(), full.frames.size());
    for (std::size_t k = 0; k < v.frames.size(); ++k) {
        ASSERT_TRUE(testing::SameRgb(v.frames[k], full.frames[k])) << "frame " << k;
        ASSERT_NEAR(v.pts_s[k], full.pts_s[k], 1e-9) << "frame " << k;
    }
}

TEST(VideoRender, JsonSummaryReportsTheRun) {
    const std::string dir = ScratchDir("video_render_json");
    const auto r = RunCli(Throw() + " -q --frames 0:10 --json -o clip.mp4", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("\"frames\":10,"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\"bytes\":" + std::to_string(fs::file_size(dir + "/clip.mp4")) + ","),
              std::string::npos)
        << r.out;
    EXPECT_EQ(r.err, "");  // --quiet: no progress, no summary line
}

TEST(VideoRender, JsonSummaryOfAHostilePathIsValidJson) {
    // A quote, a backslash, a newline, a tab and a byte that is not UTF-8 in the output's name:
    // the summary is written by nlohmann::json, so it stays one valid JSON object.
    const std::string dir = ScratchDir("video_render_json_hostile");
    const std::string name = "a\"b\\c\nd\te\xff.mp4";
    const auto r = RunCli(Throw() + " -q --frames 0:2 --json -o '" + name + "'", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir + "/" + name));
    const auto summary = nlohmann::json::parse(r.out);  // throws (fails the test) if invalid
    EXPECT_EQ(summary.at("output").get<std::string>(), "a\"b\\c\nd\te\xef\xbf\xbd.mp4");
    EXPECT_EQ(summary.at("frames").get<int>(), 2);
    EXPECT_EQ(summary.at("bytes").get<std::uint64_t>(), fs::file_size(dir + "/" + name));
}

TEST(VideoRender, BadRequestsAreOneLineUsageErrors) {
    const std::string dir = ScratchDir("video_render_bad");
    auto r = RunCli(Throw(321) + " -o clip.mp4", dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "error: output 'clip.mp4': 321x180: libx264 yuv420p needs an even width and height "
              "(or lossless FFV1 in .mkv)\n");
    r = RunCli(Throw() + " -o clip.avi", dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("unknown format"), std::string::npos);
    r = RunCli(Throw() + " -o missing/clip.mp4", dir);
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_NE(r.err.find("directory 'missing' does not exist"), std::string::npos);
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(VideoRender, FullDiskFailsCleanlyAndKeepsThePriorFile) {
    const std::string dir = ScratchDir("video_render_disk_full");
    { std::ofstream(dir + "/clip.mkv") << "previous"; }
    // ulimit -f counts 1024-byte blocks in dash and bash: 200 KiB, far below the lossless clip.
    const auto r = RunCli(Throw() + " -q --lossless -o clip.mkv", dir, "ulimit -f 200;");
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(Slurp(dir + "/clip.mkv"), "previous");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

TEST(VideoRender, InterruptStopsQuicklyLeavesNothingAndKeepsThePriorFile) {
    const std::string dir = ScratchDir("video_render_sigint");
    const std::string out = dir + "/clip.mp4";
    { std::ofstream(out) << "previous"; }
    const std::string asf = testing::DataDir() + "/skeleton.asf";
    const std::string amc = testing::DataDir() + "/throw.amc";
    // 100x slow motion: 13 000 frames, far more than it renders before the signal.
    std::vector<std::string> args = {MOCAP_BINARY, "render",  asf,   amc,        "--speed",
                                     "0.01",       "--width", "320", "--height", "180",
                                     "-q",         "-o",      out};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, MOCAP_BINARY, nullptr, nullptr, argv.data(), environ), 0);
    // Wait until it is encoding (its temporary file exists), then a little more.
    const auto start = std::chrono::steady_clock::now();
    while (testing::TempFilesIn(dir).empty() &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ASSERT_FALSE(testing::TempFilesIn(dir).empty());
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    const auto signalled = std::chrono::steady_clock::now();
    ASSERT_EQ(kill(pid, SIGINT), 0);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    const double stop_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    EXPECT_LT(stop_s, 2.0);  // a frame or two, plus tearing down the encoder
    EXPECT_EQ(Slurp(out), "previous");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

}  // namespace
}  // namespace mocap
