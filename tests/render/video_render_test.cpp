// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `render -o VIDEO` end to end: the real binary renders the demo throw (OSMesa) and encodes it;
// the file is decoded independently and checked against stills of the same frames, against
// itself rendered in parts, and under failure (interrupt, full disk, bad requests).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "child_process.h"
#include "decode_video.h"
#include "io/image_file.h"
#include "pipeline/frame_pipeline.h"
#include "spec/render_spec.h"
#include "test_support.h"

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

// Stills `begin` to `end` - 1 of `flags` rendered as one image sequence (one process, through the
// same pipeline as a video); element i is frame begin + i.
std::vector<core::Image> Stills(const std::string& dir, const std::string& flags, int begin,
                                int end) {
    const std::string range = std::to_string(begin) + ":" + std::to_string(end);
    const auto r = RunCli(Throw() + flags + " -q --frames " + range + " -o 'seq_%04d.png'", dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<core::Image> stills;
    for (int k = begin; k < end; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "/seq_%04d.png", k);
        auto image = io::ReadImage(dir + name);
        EXPECT_TRUE(image) << name;
        stills.push_back(image ? std::move(*image) : core::Image());
    }
    return stills;
}

// The demo throw moves from frame 16 to 96 (30 fps); frames 0-15 are identical and 97-134 all but
// still. Measured PSNR between neighbouring 320x180 stills: 36.5-38 dB at frames 50-62, the
// fastest part of the throw, 38-42 dB over the rest of 20-95.
TEST(VideoRender, LosslessFramesAreTheRenderedStills) {
    const std::string dir = ScratchDir("video_render_lossless");
    const int begin = 46, end = 58;  // every frame differs from both neighbours
    const auto r = RunCli(Throw() + " -q --frames 46:58 --lossless -o clip.mkv", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto v = DecodeVideo(dir + "/clip.mkv");
    ASSERT_EQ(v.error, "");
    ASSERT_EQ(v.frames.size(), std::size_t(end - begin));
    const auto s = Stills(dir, "", begin - 1, end + 1);  // s[k - begin + 1] is still k
    ASSERT_EQ(s.size(), std::size_t(end - begin + 2));
    ASSERT_TRUE(testing::SameRgb(s[52 - begin + 1], Still(dir, 52)));  // sequence == --frame
    for (int i = 0; i < end - begin; ++i) {
        const int k = begin + i;
        EXPECT_TRUE(testing::SameRgb(v.frames[i], s[i + 1])) << "frame " << k;
        EXPECT_FALSE(testing::SameRgb(v.frames[i], s[i])) << "frame " << k << " is still " << k - 1;
        EXPECT_FALSE(testing::SameRgb(v.frames[i], s[i + 2]))
            << "frame " << k << " is still " << k + 1;
    }
}

// Orbiting close, the run leaves the frame through its bottom edge at frames 80-100: a frame
// then changes in nothing (its rectangle clipped to nothing at the edge), and the video is every
// frame still, the same as the stills (it failed as an internal error once).
TEST(VideoRender, AFigureLeavingTheFrameKeepsEveryFrame) {
    const std::string dir = ScratchDir("video_render_leaving");
    const std::string run = "render '" + testing::DataDir() + "/skeleton.asf' '" +
                            testing::DataDir() + "/run.amc' --camera orbit --distance 3 " +
                            "--width 320 --height 180 -q --frames 80:100";
    const auto r = RunCli(run + " --lossless -o clip.mkv", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_EQ(RunCli(run + " -o 'seq_%04d.png'", dir).exit_code, 0);
    const auto v = DecodeVideo(dir + "/clip.mkv");
    ASSERT_EQ(v.error, "");
    ASSERT_EQ(v.frames.size(), 20u);
    for (int k = 80; k < 100; ++k) {
        char name[32];
        std::snprintf(name, sizeof name, "/seq_%04d.png", k);
        auto still = io::ReadImage(dir + name);
        ASSERT_TRUE(still) << name;
        EXPECT_TRUE(testing::SameRgb(v.frames[k - 80], *still)) << "frame " << k;
    }
}

TEST(VideoRender, H264MatchesTheRequestAndTheStills) {
    const std::string dir = ScratchDir("video_render_h264");
    // 0.5x speed at 30 fps: the 135-frame demo becomes 269 frames. Render 24 of them from the
    // fastest part of the throw (output 104-127 is source 52-63.5).
    const std::string warped = " --speed 0.5 --fps 30";
    const int begin = 104, end = 128;
    const auto r = RunCli(Throw() + warped + " -q --frames 104:128 -o clip.mp4", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto v = DecodeVideo(dir + "/clip.mp4");
    ASSERT_EQ(v.error, "");
    EXPECT_EQ(v.codec, "h264");
    EXPECT_EQ(v.width, 320);
    EXPECT_EQ(v.height, 180);
    EXPECT_TRUE(testing::IsBt709Yuv420pLimited(v));
    ASSERT_EQ(v.frames.size(), std::size_t(end - begin));
    EXPECT_NEAR(v.duration_s, 0.8, 1e-6);
    for (int i = 0; i < end - begin; ++i) ASSERT_NEAR(v.pts_s[i], i / 30.0, 1e-9) << "frame " << i;
    const auto s = Stills(dir, warped, begin - 1, end + 1);  // s[k - begin + 1] is still k
    ASSERT_EQ(s.size(), std::size_t(end - begin + 2));
    // At 0.5x, output frame 2j shows source frame j.
    EXPECT_TRUE(testing::SameRgb(s[104 - begin + 1], Still(dir, 52)));
    // Decoded frame k against stills k-1, k, k+1, measured at CRF 20 (4:2:0 chroma on thin limbs;
    // the default framing shows the thrower at about 60% of the frame's height): 37.0-38.8 dB to
    // still k, and still k ahead of its neighbours by more than 1.5 dB. A video one frame out
    // fails the margin.
    for (int i = 0; i < end - begin; ++i) {
        const int k = begin + i;
        const double own = testing::Psnr(v.frames[i], s[i + 1]);
        const double prev = testing::Psnr(v.frames[i], s[i]);
        const double next = testing::Psnr(v.frames[i], s[i + 2]);
        EXPECT_GT(own, 36.0) << "frame " << k;
        EXPECT_GT(own - std::max(prev, next), 1.5)
            << "frame " << k << ": " << own << " dB to still " << k << ", " << prev << " to "
            << k - 1 << ", " << next << " to " << k + 1;
    }
}

// The default MP4 (H.264 CRF 20 veryfast, 4:2:0) of the whole demo throw at 640x360, every
// frame against the same frame of the lossless render (the rendered bytes). Each frame's
// changed rectangle alone is read back and converted (FrameConverter), so a change lost or
// late would leave the previous frame showing. Measured with the default framing (the thrower
// at about 60% of the frame's height): 39.6 dB lowest, mean 42.1; in the moving part (frames
// 20-95) more than 1.5 dB below the own frame to the previous lossless frame.
TEST(VideoRender, DefaultMp4IsWithinItsPsnrOfTheLosslessRender) {
    const std::string dir = ScratchDir("video_render_quality");
    ASSERT_EQ(RunCli(Throw(640) + " --height 360 -q -o clip.mp4", dir).exit_code, 0);
    ASSERT_EQ(RunCli(Throw(640) + " --height 360 -q --lossless -o clip.mkv", dir).exit_code, 0);
    const auto mp4 = DecodeVideo(dir + "/clip.mp4");
    const auto mkv = DecodeVideo(dir + "/clip.mkv");
    ASSERT_EQ(mp4.error, "");
    ASSERT_EQ(mkv.error, "");
    ASSERT_EQ(mp4.frames.size(), 135u);
    ASSERT_EQ(mkv.frames.size(), 135u);
    double sum = 0;
    for (std::size_t i = 0; i < mp4.frames.size(); ++i) {
        const double own = testing::Psnr(mp4.frames[i], mkv.frames[i]);
        sum += own;
        EXPECT_GT(own, 38.5) << "frame " << i;
        if (i < 20 || i >= 96) continue;
        const double previous = testing::Psnr(mp4.frames[i], mkv.frames[i - 1]);
        EXPECT_GT(own - previous, 1.5) << "frame " << i << ": " << own << " dB to its own frame, "
                                       << previous << " to the one before";
    }
    EXPECT_GT(sum / 135, 41.5);
}

// Two render threads (the second on the companion backend, its own llvmpipe screen) share the
// frames, each frame read back where it differs from the one before, whichever thread drew
// that: the files are the same bytes as from one thread, lossless and H.264 alike.
TEST(VideoRender, TwoRenderThreadsWriteTheSameFilesAsOne) {
    const std::string dir = ScratchDir("video_render_threads");
    for (const std::string threads : {"1", "2"}) {
        const std::string flags = " -q --encoder-threads 1 --render-threads " + threads;
        ASSERT_EQ(RunCli(Throw() + flags + " -o clip" + threads + ".mp4", dir).exit_code, 0);
        // Either backend first: the second thread's is the other one.
        for (const std::string gl : {"osmesa", "egl"}) {
            const std::string out = " --gl " + gl + " --lossless -o clip" + threads + gl + ".mkv";
            ASSERT_EQ(RunCli(Throw() + flags + out, dir).exit_code, 0);
        }
    }
    const std::string mp4 = testing::Slurp(dir + "/clip1.mp4");
    ASSERT_GT(mp4.size(), 1000u);
    EXPECT_TRUE(mp4 == testing::Slurp(dir + "/clip2.mp4"));
    const auto one = DecodeVideo(dir + "/clip1osmesa.mkv");
    ASSERT_EQ(one.frames.size(), 135u);
    for (const char* other : {"clip2osmesa.mkv", "clip1egl.mkv", "clip2egl.mkv"}) {
        const auto two = DecodeVideo(dir + "/" + other);
        ASSERT_EQ(two.frames.size(), 135u) << other;
        for (std::size_t i = 0; i < one.frames.size(); ++i) {
            EXPECT_TRUE(testing::SameRgb(one.frames[i], two.frames[i])) << other << " frame " << i;
        }
    }
    const auto verbose = RunCli(Throw() + " --frames 0:4 --render-threads 2 -v -o v.mp4", dir);
    ASSERT_EQ(verbose.exit_code, 0) << verbose.err;
    EXPECT_NE(verbose.err.find("render threads: 2 (the second on egl"), std::string::npos)
        << verbose.err;
    // With no EGL vendor to load, the second thread cannot have its context: one thread renders
    // the same frames.
    const auto alone = RunCli(Throw() + " --render-threads 2 -v --lossless -o alone.mkv", dir,
                              "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
    ASSERT_EQ(alone.exit_code, 0) << alone.err;
    EXPECT_NE(alone.err.find("one render thread: "), std::string::npos) << alone.err;
    EXPECT_NE(alone.err.find("render threads: 1\n"), std::string::npos) << alone.err;
    const auto frames = DecodeVideo(dir + "/alone.mkv");
    ASSERT_EQ(frames.frames.size(), 135u);
    for (std::size_t i = 0; i < one.frames.size(); ++i) {
        EXPECT_TRUE(testing::SameRgb(one.frames[i], frames.frames[i])) << "frame " << i;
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
    // A quote, a backslash, a space and a byte that is not UTF-8 in the output's name: the
    // summary is written by nlohmann::json, so it stays one valid JSON object. (Control
    // characters are refused in every path: see the next test.)
    const std::string dir = ScratchDir("video_render_json_hostile");
    const std::string name = "a\"b\\c d\xff.mp4";
    const auto r = RunCli(Throw() + " -q --frames 0:2 --json -o '" + name + "'", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_TRUE(fs::exists(dir + "/" + name));
    const auto summary = nlohmann::json::parse(r.out);  // throws (fails the test) if invalid
    EXPECT_EQ(summary.at("output").get<std::string>(), "a\"b\\c d\xef\xbf\xbd.mp4");
    EXPECT_EQ(summary.at("frames").get<int>(), 2);
    EXPECT_EQ(summary.at("bytes").get<std::uint64_t>(), fs::file_size(dir + "/" + name));
}

TEST(VideoRender, ControlCharactersInTheOutputNameAreRefused) {
    const std::string dir = ScratchDir("video_render_control_name");
    const auto r = RunCli(Throw() + " -q --frames 0:2 --json -o 'a\nb\tc.mp4'", dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err,
              "error: --output has the control character \\x0a (expected a file name without "
              "control characters)\n");
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(fs::is_empty(dir));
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

// OpenImageIO's PNG writer reported no error for a write that failed: under a file-size limit
// a still or a sequence's frames were left truncated, with exit 0. Each format now fails
// cleanly (the bytes are written and checked by the program, or, for TIFF, read back).
TEST(ImageRender, AFileSizeLimitFailsEveryFormatCleanlyAndKeepsThePriorFile) {
    const std::string dir = ScratchDir("image_render_file_size_limit");
    for (const std::string ext : {"png", "jpg", "tif", "exr"}) {
        SCOPED_TRACE(ext);
        const std::string name = "still." + ext;
        { std::ofstream(dir + "/" + name) << "previous"; }
        // ulimit -f counts 1024-byte blocks: 8 KiB, under any of these 320x180 frames.
        const auto r = RunCli(Throw() + " -q --frame 40 -o " + name, dir, "ulimit -f 8;");
        EXPECT_EQ(r.exit_code, 4) << r.err;
        EXPECT_EQ(r.err.rfind("error: " + name + ": could not write", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(Slurp(dir + "/" + name), "previous");
        EXPECT_TRUE(testing::TempFilesIn(dir).empty());
    }
    const auto r = RunCli(Throw() + " -q --frames 40:43 -o 'seq_%04d.png'", dir, "ulimit -f 8;");
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/seq_0040.png"));
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

// `render SKELETON MOTION args...` on the demo throw, as a child process (standard error to
// `err`).
class RenderProcess : public testing::ChildProcess {
  public:
    RenderProcess(const std::vector<std::string>& args, const std::string& err)
        : ChildProcess(WithClip(args), err) {}

  private:
    static std::vector<std::string> WithClip(const std::vector<std::string>& args) {
        std::vector<std::string> all = {"render", testing::DataDir() + "/skeleton.asf",
                                        testing::DataDir() + "/throw.amc"};
        all.insert(all.end(), args.begin(), args.end());
        return all;
    }
};

// The frames of `dir`/f_NNNNN.png under their final names (temporary files start with '.').
std::vector<int> FramesIn(const std::string& dir) {
    std::vector<int> frames;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.size() == 11 && name.starts_with("f_") && name.ends_with(".png")) {
            frames.push_back(std::stoi(name.substr(2, 5)));
        }
    }
    std::sort(frames.begin(), frames.end());
    return frames;
}

// The frame an interrupted run stopped before ("... at frame K ..."), or -1.
int StoppedAtFrame(const std::string& err) {
    std::smatch m;
    const std::regex at("interrupted by SIGINT at frame ([0-9]+)");
    return std::regex_search(err, m, at) ? std::stoi(m[1]) : -1;
}

// Bounded by events, not seconds: the child is frozen (SIGSTOP) once a few frames are on disk,
// the N frames there are counted, and SIGINT arrives while it is frozen. The pipeline checks for
// the signal before each frame and then drains what it holds, so after the signal it renders at
// most `slots` + 1 more frames: those in its slots (rendering, queued, being written) and one the
// renderer may already be waiting a slot for. The stopping frame K comes from the error message,
// so the bound holds whatever the binary leaves; it leaves nothing (a sequence is all or nothing),
// so the frames counted are the staged temporary files. With two render threads each holds its
// own slots and may be waiting for one.
TEST(VideoRender, InterruptedSequenceStopsWithinTheFramesInFlight) {
    const std::string dir = ScratchDir("video_render_sigint_sequence");
    const std::string err = dir + "/stderr.txt";
    // A sequence is all or nothing (io/image_sequence_sink.h): while it renders, each finished
    // frame waits under a temporary name (".f_NNNNN.png.tmp-PID-N.png"); the image library's own
    // temporary file for the frame being written starts with "..", and is not counted.
    const auto staged = [&] {
        int n = 0;
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            if (name.starts_with(".f_") && name.find(".tmp-") != std::string::npos) ++n;
        }
        return n;
    };
    // 100x slow motion: 13 400 frames, far more than it renders before the signal.
    RenderProcess render(
        {"--speed", "0.01", "--width", "320", "--height", "180", "-q", "-o", dir + "/f_%05d.png"},
        err);
    ASSERT_TRUE(render.started());
    ASSERT_TRUE(render.WaitFor([&] { return staged() >= 3; })) << Slurp(err);
    ASSERT_TRUE(render.Signal(SIGSTOP));
    ASSERT_TRUE(render.WaitStopped());
    const int written = staged();  // frames 0 .. N-1, whole, not yet in place
    EXPECT_TRUE(FramesIn(dir).empty());
    ASSERT_TRUE(render.Signal(SIGINT));
    ASSERT_TRUE(render.Signal(SIGCONT));
    EXPECT_EQ(render.Wait(), 130);
    const int stopped_at = StoppedAtFrame(Slurp(err));
    ASSERT_GE(stopped_at, written) << Slurp(err);
    const int workers = spec::kMaxRenderThreads;
    const int slots = workers * pipeline::SlotsPerWorker({}, workers);
    EXPECT_LE(stopped_at - written, slots + workers) << written << " frames written at the signal";
    // Nothing is left: no frame under its name, no temporary file.
    EXPECT_TRUE(FramesIn(dir).empty());
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

TEST(VideoRender, InterruptedVideoLeavesNothingAndKeepsThePriorFile) {
    const std::string dir = ScratchDir("video_render_sigint_video");
    const std::string out = dir + "/clip.mp4";
    const std::string err = dir + "/stderr.txt";
    { std::ofstream(out) << "previous"; }
    // A 10-minute loop of the throw. CRF 0 and all key frames make each packet tens of KiB, so the
    // muxer's buffer reaches the temporary file within about 40 frames: once it holds 64 KiB
    // (its header alone is 48 bytes) frames have gone through the encoder and the muxer, so the
    // signal lands mid-stream.
    RenderProcess render({"--outside", "loop", "--duration", "600", "--width", "320", "--height",
                          "180", "--crf", "0", "--gop", "1", "-q", "-o", out},
                         err);
    ASSERT_TRUE(render.started());
    const bool encoding = render.WaitFor([&] {
        for (const auto& temp : testing::TempFilesIn(dir)) {
            std::error_code ec;
            const auto size = fs::file_size(temp, ec);
            if (!ec && size >= 64 * 1024) return true;
        }
        return false;
    });
    ASSERT_TRUE(encoding) << Slurp(err);
    ASSERT_TRUE(render.Signal(SIGINT));
    EXPECT_EQ(render.Wait(), 130);
    EXPECT_EQ(Slurp(out), "previous");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

}  // namespace
}  // namespace mocap
