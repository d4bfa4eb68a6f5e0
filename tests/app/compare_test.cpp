// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `compare` on sequences and videos, through the real binary: one changed frame, a dropped
// frame, a picture shown late and a resized frame, each reported exactly with the right exit
// code; SSIM and PSNR per frame equal to what the ffmpeg command prints for the same pair (when
// it is installed); the JUnit report parses (pugixml) with the right counts. The pictures are
// made here (gradients and boxes), the videos lossless (tests/video/write_video.h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <regex>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/image_file.h"
#include "test_support.h"
#include "write_video.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;

constexpr int kW = 96, kH = 64, kFrames = 8, kFps = 25;

// Frame `i` of the clip: a gradient with a box that moves one step per frame.
core::Image Picture(int i, int width = kW, int height = kH) {
    core::Image image(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            std::uint8_t* p = image.data() + (static_cast<std::size_t>(y) * width + x) * 4;
            const bool box = x >= 8 + 6 * i && x < 28 + 6 * i && y >= 20 && y < 44;
            p[0] = box ? 230 : static_cast<std::uint8_t>(40 + x);
            p[1] = box ? 60 : static_cast<std::uint8_t>(60 + y);
            p[2] = box ? 40 : static_cast<std::uint8_t>(150 + (x + y) / 4);
            p[3] = 255;
        }
    }
    return image;
}

// `image` with a 12x12 block of it inverted (a change anyone would see).
core::Image Changed(core::Image image) {
    for (int y = 4; y < 16; ++y) {
        for (int x = 60; x < 72; ++x) {
            std::uint8_t* p = image.data() + (static_cast<std::size_t>(y) * image.width() + x) * 4;
            for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(255 - p[c]);
        }
    }
    return image;
}

std::vector<core::Image> Clip() {
    std::vector<core::Image> frames;
    for (int i = 0; i < kFrames; ++i) frames.push_back(Picture(i));
    return frames;
}

std::vector<std::int64_t> Times(int n) {
    std::vector<std::int64_t> pts;
    for (int i = 0; i < n; ++i) pts.push_back(i * 1000 / kFps);
    return pts;
}

void WriteSequence(const std::string& dir, const std::vector<core::Image>& frames,
                   const std::vector<int>& numbers) {
    fs::create_directories(dir);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof(name), "/%04d.png", numbers[i]);
        ASSERT_TRUE(io::WriteImage(dir + name, frames[i].view()));
    }
}

std::vector<int> Numbers(int n) {
    std::vector<int> v;
    for (int i = 0; i < n; ++i) v.push_back(i + 1);
    return v;
}

void WriteVideo(const std::string& path, const std::vector<core::Image>& frames,
                const std::vector<std::int64_t>& pts) {
    ASSERT_EQ(testing::WriteLosslessVideo(path, frames, pts, kFps), "");
}

// compare's JSON report for A and B, and its exit code.
struct Report {
    int exit_code = -1;
    nlohmann::json json;
    std::string err;
    const nlohmann::json& frames() const { return json["comparisons"][0]["frames"]; }
    // The frames that do not pass, as "LABEL:status".
    std::vector<std::string> NotPassing() const {
        std::vector<std::string> v;
        for (const auto& f : frames()) {
            if (f["status"] != "pass") {
                v.push_back(f["label"].get<std::string>() + ":" + f["status"].get<std::string>());
            }
        }
        return v;
    }
};

Report Compare(const std::string& dir, const std::string& a, const std::string& b,
               const std::string& extra = "") {
    const testing::RunResult r =
        RunCli("compare '" + a + "' '" + b + "' --json '" + dir + "/r.json' " + extra, dir);
    Report report;
    report.exit_code = r.exit_code;
    report.err = r.err;
    report.json = nlohmann::json::parse(testing::Slurp(dir + "/r.json"), nullptr, false);
    return report;
}

using Labels = std::vector<std::string>;

class CompareSequences : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = testing::ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
        WriteSequence(dir_ + "/a", Clip(), Numbers(kFrames));
    }
    std::string dir_;
};

TEST_F(CompareSequences, SameFramesPass) {
    WriteSequence(dir_ + "/b", Clip(), Numbers(kFrames));
    const Report r = Compare(dir_, dir_ + "/a", dir_ + "/b/%04d.png");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.frames().size(), static_cast<std::size_t>(kFrames));
    EXPECT_EQ(r.NotPassing(), Labels{});
    EXPECT_EQ(r.json["comparisons"][0]["ssim_lowest"], 1.0);
}

TEST_F(CompareSequences, OneChangedFrameFailsAlone) {
    std::vector<core::Image> b = Clip();
    b[4] = Changed(b[4]);
    WriteSequence(dir_ + "/b", b, Numbers(kFrames));
    const Report r = Compare(dir_, dir_ + "/a", dir_ + "/b");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 5:fail"});
    const auto& f = r.frames()[4];
    EXPECT_EQ(f["failing_pixels"], 144);
    EXPECT_LT(f["ssim"].get<double>(), 0.99);
}

TEST_F(CompareSequences, ADroppedFrameIsMissingAndTheRestPair) {
    std::vector<core::Image> b = Clip();
    std::vector<int> numbers = Numbers(kFrames);
    b.erase(b.begin() + 3);
    numbers.erase(numbers.begin() + 3);
    WriteSequence(dir_ + "/b", b, numbers);
    const Report r = Compare(dir_, dir_ + "/a", dir_ + "/b");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 4:missing"});
}

TEST_F(CompareSequences, AResizedFrameIsASizeMismatch) {
    std::vector<core::Image> b = Clip();
    b[2] = Picture(2, kW + 8, kH);
    WriteSequence(dir_ + "/b", b, Numbers(kFrames));
    const Report r = Compare(dir_, dir_ + "/a", dir_ + "/b");
    EXPECT_EQ(r.exit_code, 6) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 3:size"});
}

TEST_F(CompareSequences, WithinFailBeyondWarnWarns) {
    std::vector<core::Image> b = Clip();
    b[1] = Changed(b[1]);  // 144 of 6144 pixels: 2.3%
    WriteSequence(dir_ + "/b", b, Numbers(kFrames));
    const Report r = Compare(dir_, dir_ + "/a", dir_ + "/b", "--failpercent 5 --warnpercent 1");
    EXPECT_EQ(r.exit_code, 8) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 2:warn"});
    EXPECT_EQ(r.json["verdict"], "WARNING");
}

TEST_F(CompareSequences, MinSsimFailsWhatThePixelThresholdsPass) {
    std::vector<core::Image> b = Clip();
    b[6] = Changed(b[6]);
    WriteSequence(dir_ + "/b", b, Numbers(kFrames));
    EXPECT_EQ(Compare(dir_, dir_ + "/a", dir_ + "/b", "--failpercent 5").exit_code, 0);
    const Report r = Compare(dir_, dir_ + "/a", dir_ + "/b", "--failpercent 5 --min-ssim 0.99");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 7:fail"});
}

class CompareVideos : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = testing::ScratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
        WriteVideo(dir_ + "/a.mkv", Clip(), Times(kFrames));
    }
    std::string dir_;
};

TEST_F(CompareVideos, SameVideosPassAndMatchTheirImages) {
    WriteVideo(dir_ + "/b.mkv", Clip(), Times(kFrames));
    const Report r = Compare(dir_, dir_ + "/a.mkv", dir_ + "/b.mkv");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.frames().size(), static_cast<std::size_t>(kFrames));
    // A lossless video's pictures score as the images they were made from.
    WriteSequence(dir_ + "/seq", Clip(), Numbers(kFrames));
    const Report mixed = Compare(dir_, dir_ + "/seq", dir_ + "/b.mkv");
    EXPECT_EQ(mixed.exit_code, 0) << mixed.err;
    EXPECT_EQ(mixed.NotPassing(), Labels{});
}

TEST_F(CompareVideos, OneChangedFrameFailsAlone) {
    std::vector<core::Image> b = Clip();
    b[5] = Changed(b[5]);
    WriteVideo(dir_ + "/b.mkv", b, Times(kFrames));
    const Report r = Compare(dir_, dir_ + "/a.mkv", dir_ + "/b.mkv");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 5:fail"});
    EXPECT_EQ(r.frames()[5]["failing_pixels"], 144);
}

TEST_F(CompareVideos, ADroppedFrameIsMissingAndTheRestPair) {
    std::vector<core::Image> b = Clip();
    std::vector<std::int64_t> pts = Times(kFrames);
    b.erase(b.begin() + 3);
    pts.erase(pts.begin() + 3);  // a gap in the times, as a dropped frame leaves
    WriteVideo(dir_ + "/b.mkv", b, pts);
    const Report r = Compare(dir_, dir_ + "/a.mkv", dir_ + "/b.mkv");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 3:missing"});
}

TEST_F(CompareVideos, APictureShownLateIsATimeMismatch) {
    std::vector<std::int64_t> pts = Times(kFrames);
    pts[6] += 15;  // 15 ms late: 0.375 of a frame at 25 fps
    WriteVideo(dir_ + "/b.mkv", Clip(), pts);
    const Report r = Compare(dir_, dir_ + "/a.mkv", dir_ + "/b.mkv");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.NotPassing(), Labels{"frame 6:time"});
    EXPECT_NEAR(r.frames()[6]["b"]["time_s"].get<double>(), 0.255, 1e-9);
}

TEST_F(CompareVideos, AResizedVideoIsASizeMismatch) {
    std::vector<core::Image> b;
    for (int i = 0; i < kFrames; ++i) b.push_back(Picture(i, kW, kH + 16));
    WriteVideo(dir_ + "/b.mkv", b, Times(kFrames));
    const Report r = Compare(dir_, dir_ + "/a.mkv", dir_ + "/b.mkv");
    EXPECT_EQ(r.exit_code, 6) << r.err;
    EXPECT_EQ(r.json["comparisons"][0]["counts"]["size"], kFrames);
}

// What `ffmpeg -lavfi FILTER=stats_file=-` prints for A and B, one line per frame.
std::vector<std::string> FfmpegStats(const std::string& dir, const std::string& a,
                                     const std::string& b, const std::string& filter) {
    const std::string out = dir + "/" + filter + ".txt";
    const std::string cmd = "ffmpeg -nostdin -hide_banner -loglevel error -i '" + a + "' -i '" + b +
                            "' -lavfi '[0][1]" + filter + "=stats_file=-' -f null - > '" + out +
                            "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::vector<std::string> lines;
    std::istringstream in(testing::Slurp(out));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

double Field(const std::string& line, const std::string& key) {
    std::smatch m;
    if (!std::regex_search(line, m, std::regex(key + ":([-0-9.inf]+)"))) return NAN;
    return m[1] == "inf" ? INFINITY : std::stod(m[1]);
}

// Our per-frame figures and ffmpeg's, for A and B (same frame count).
void ExpectFfmpegFigures(const std::string& dir, const std::string& a, const std::string& b) {
    const Report r = Compare(dir, a, b, "--failpercent 100 --hardfail 1");
    ASSERT_FALSE(r.json.is_discarded()) << r.err;
    const std::vector<std::string> ssim = FfmpegStats(dir, a, b, "ssim");
    const std::vector<std::string> psnr = FfmpegStats(dir, a, b, "psnr");
    ASSERT_EQ(ssim.size(), r.frames().size());
    ASSERT_EQ(psnr.size(), r.frames().size());
    for (std::size_t i = 0; i < ssim.size(); ++i) {
        const auto& f = r.frames()[i];
        EXPECT_NEAR(f["ssim"].get<double>(), Field(ssim[i], "All"), 1e-6) << ssim[i];
        const double theirs = Field(psnr[i], "psnr_avg");
        if (std::isinf(theirs)) {
            EXPECT_TRUE(f["psnr_db"].is_null()) << "frame " << i;  // JSON has no infinity
        } else {
            EXPECT_NEAR(f["psnr_db"].get<double>(), theirs, 0.005) << psnr[i];
        }
    }
}

bool HaveFfmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

TEST(CompareMetrics, EqualTheFfmpegCommandsFigures) {
    if (!HaveFfmpeg()) GTEST_SKIP() << "the ffmpeg command is not installed (Debian: ffmpeg)";
    const std::string dir = testing::ScratchDir("compare_ffmpeg");
    std::vector<core::Image> b = Clip();
    for (int i : {1, 4, 6}) b[i] = Changed(b[i]);
    b[4] = Changed(Picture(5));
    ASSERT_TRUE(io::WriteImage(dir + "/a.png", Clip()[4].view()));
    ASSERT_TRUE(io::WriteImage(dir + "/b.png", b[4].view()));
    ExpectFfmpegFigures(dir, dir + "/a.png", dir + "/b.png");
    WriteVideo(dir + "/a.mkv", Clip(), Times(kFrames));
    WriteVideo(dir + "/b.mkv", b, Times(kFrames));
    ExpectFfmpegFigures(dir, dir + "/a.mkv", dir + "/b.mkv");
}

TEST(CompareReports, JunitParsesWithTheRightCounts) {
    const std::string dir = testing::ScratchDir("compare_junit");
    WriteSequence(dir + "/a", Clip(), Numbers(kFrames));
    std::vector<core::Image> b = Clip();
    b[2] = Changed(b[2]);
    b[5] = Changed(b[5]);
    WriteSequence(dir + "/b", b, Numbers(kFrames));
    const Report r = Compare(dir, dir + "/a", dir + "/b", "--junit '" + dir + "/r.xml'");
    ASSERT_EQ(r.exit_code, 1) << r.err;
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_file((dir + "/r.xml").c_str());
    ASSERT_TRUE(parsed) << parsed.description();
    const pugi::xml_node suites = doc.child("testsuites");
    EXPECT_EQ(suites.attribute("tests").as_int(), kFrames);
    EXPECT_EQ(suites.attribute("failures").as_int(), 2);
    const pugi::xml_node suite = suites.child("testsuite");
    EXPECT_EQ(suite.attribute("tests").as_int(), kFrames);
    EXPECT_EQ(suite.attribute("failures").as_int(), 2);
    EXPECT_EQ(suite.attribute("errors").as_int(), 0);
    EXPECT_FALSE(std::string(suite.attribute("timestamp").value()).empty());
    int cases = 0;
    std::vector<std::string> failed;
    for (const pugi::xml_node tc : suite.children("testcase")) {
        ++cases;
        if (const pugi::xml_node f = tc.child("failure")) {
            failed.push_back(tc.attribute("name").value());
            EXPECT_NE(std::string(f.attribute("message").value()).find("144 pixels"),
                      std::string::npos);
        }
    }
    EXPECT_EQ(cases, kFrames);
    EXPECT_EQ(failed, (Labels{"frame 3", "frame 6"}));
}

TEST(CompareReports, HtmlReportHoldsTheFailingFramesPictures) {
    const std::string dir = testing::ScratchDir("compare_html");
    WriteSequence(dir + "/a", Clip(), Numbers(kFrames));
    std::vector<core::Image> b = Clip();
    b[2] = Changed(b[2]);
    WriteSequence(dir + "/b", b, Numbers(kFrames));
    const Report r = Compare(dir, dir + "/a", dir + "/b", "--html '" + dir + "/report'");
    ASSERT_EQ(r.exit_code, 1) << r.err;
    const std::string html = testing::Slurp(dir + "/report/index.html");
    EXPECT_NE(html.find("frame 3"), std::string::npos);
    std::vector<std::string> pictures;
    for (const auto& e : fs::recursive_directory_iterator(dir + "/report/frames")) {
        if (e.is_regular_file()) pictures.push_back(e.path().filename().string());
    }
    std::sort(pictures.begin(), pictures.end());
    EXPECT_EQ(pictures, (Labels{"f2.a.png", "f2.b.png", "f2.diff.png"}));
    EXPECT_EQ(testing::TempFilesIn(dir + "/report"), Labels{});
}

}  // namespace
}  // namespace mocap
