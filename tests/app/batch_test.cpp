// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `batch` end to end, on the real binary: a folder of clips with a broken one in the middle,
// resuming after SIGKILL, shards, chunks joined, manifests.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "decode_video.h"
#include "test_support.h"

namespace mocap::app {
namespace {

namespace fs = std::filesystem;
using ::mocap::testing::RunCli;
using ::mocap::testing::RunResult;
using ::mocap::testing::Slurp;

// Small, fast renders; lossless, so that frames compare exactly.
constexpr const char* kSmall = "--width 96 --height 64 --lossless";

void Copy(const std::string& from, const std::string& to) {
    fs::create_directories(fs::path(to).parent_path());
    fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

// A CMU-like tree of the project's own clips:
//   in/throw.amc + in/skeleton.asf               one ASF in the folder
//   in/s01/01.asf 02.asf 01_01.amc 02_05.amc     paired by name prefix
//   in/s02/x.asf y.asf z.amc                     several ASFs, none a prefix: fails
//   in/s03/skeleton.asf broken.amc run.amc       a broken clip between two good ones
std::string MakeTree(const std::string& dir) {
    const std::string data = testing::DataDir();
    const std::string in = dir + "/in";
    Copy(data + "/skeleton.asf", in + "/skeleton.asf");
    Copy(data + "/throw.amc", in + "/throw.amc");
    Copy(data + "/skeleton.asf", in + "/s01/01.asf");
    Copy(data + "/skeleton.asf", in + "/s01/02.asf");
    Copy(data + "/run.amc", in + "/s01/01_01.amc");
    Copy(data + "/throw.amc", in + "/s01/02_05.amc");
    Copy(data + "/skeleton.asf", in + "/s02/x.asf");
    Copy(data + "/skeleton.asf", in + "/s02/y.asf");
    Copy(data + "/run.amc", in + "/s02/z.amc");
    Copy(data + "/skeleton.asf", in + "/s03/skeleton.asf");
    std::ofstream(in + "/s03/broken.amc") << ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 x\n";
    Copy(data + "/run.amc", in + "/s03/run.amc");
    return in;
}

nlohmann::json Summary(const RunResult& r) {
    EXPECT_FALSE(r.out.empty()) << r.err;
    return r.out.empty() ? nlohmann::json() : nlohmann::json::parse(r.out);
}

std::map<std::string, std::string> StatusByName(const nlohmann::json& summary) {
    std::map<std::string, std::string> status;
    for (const auto& clip : summary.at("clips")) status[clip.at("name")] = clip.at("status");
    return status;
}

// Every file under `dir`, relative, with its bytes.
std::map<std::string, std::string> Files(const std::string& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = Slurp(e.path());
    }
    return files;
}

// The files that hold pixels, decoded: the videos' frames, and the images as bytes.
std::map<std::string, std::vector<core::Image>> Frames(const std::string& dir) {
    std::map<std::string, std::vector<core::Image>> frames;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.path().extension() != ".mkv") continue;
        const auto v = testing::DecodeVideo(e.path().string());
        EXPECT_TRUE(v.error.empty()) << e.path() << ": " << v.error;
        frames[fs::relative(e.path(), dir).string()] = v.frames;
    }
    return frames;
}

void ExpectSameFrames(const std::string& a, const std::string& b) {
    const auto fa = Frames(a);
    const auto fb = Frames(b);
    ASSERT_EQ(fa.size(), fb.size());
    for (const auto& [name, frames] : fa) {
        ASSERT_TRUE(fb.count(name)) << name;
        ASSERT_EQ(frames.size(), fb.at(name).size()) << name;
        for (std::size_t i = 0; i < frames.size(); ++i) {
            ASSERT_TRUE(testing::SameRgb(frames[i], fb.at(name)[i])) << name << " frame " << i;
        }
    }
}

TEST(Batch, FolderRendersEveryClipAndReportsTheBrokenOnes) {
    const std::string dir = testing::ScratchDir("batch_folder");
    MakeTree(dir);
    const RunResult r = RunCli(std::string("batch in -o out --json ") + kSmall, dir);
    EXPECT_EQ(r.exit_code, 7) << r.err;  // some clips failed, the others are done
    const auto status = StatusByName(Summary(r));
    const std::map<std::string, std::string> expected = {
        {"throw.mkv", "rendered"}, {"s01/01_01.mkv", "rendered"}, {"s01/02_05.mkv", "rendered"},
        {"s02/z.mkv", "failed"},   {"s03/broken.mkv", "failed"},  {"s03/run.mkv", "rendered"}};
    EXPECT_EQ(status, expected);
    // The errors name the folder, and the file, line and column.
    EXPECT_NE(r.err.find("s02: the folder has 2 skeletons (x.asf, y.asf) and none is named as "
                         "the start of z.amc"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("s03/broken.amc:4:"), std::string::npos) << r.err;
    // Each video has its poster and contact sheet and record beside it; nothing else is left.
    std::set<std::string> names;
    for (const auto& [name, bytes] : Files(dir + "/out")) names.insert(name);
    for (const char* clip : {"throw", "s01/01_01", "s01/02_05", "s03/run"}) {
        for (const char* suffix : {".mkv", ".mkv.batch.json", ".poster.png", ".sheet.png"}) {
            EXPECT_EQ(names.erase(std::string(clip) + suffix), 1u) << clip << suffix;
        }
    }
    EXPECT_TRUE(names.empty()) << *names.begin();
    // s01's clips were paired with the ASF their names begin with.
    const auto record = nlohmann::json::parse(Slurp(dir + "/out/s01/02_05.mkv.batch.json"));
    EXPECT_EQ(record["facts"]["source"], "02.asf + 02_05.amc");
}

TEST(Batch, ReRunSkipsWhatIsCompleteAndRedoesWhatChanged) {
    const std::string dir = testing::ScratchDir("batch_rerun");
    MakeTree(dir);
    ASSERT_EQ(RunCli(std::string("batch in -o out -q ") + kSmall, dir).exit_code, 7);
    const auto before = Files(dir + "/out");
    RunResult r = RunCli(std::string("batch in -o out --json ") + kSmall, dir);
    EXPECT_EQ(r.exit_code, 7);
    auto status = StatusByName(Summary(r));
    EXPECT_EQ(status["throw.mkv"], "skipped");
    EXPECT_EQ(status["s03/run.mkv"], "skipped");
    EXPECT_EQ(Files(dir + "/out"), before);
    // A changed input redoes its clip only; a deleted output redoes its clip.
    std::ofstream(dir + "/in/s03/run.amc", std::ios::app) << "\n";
    fs::remove(dir + "/out/throw.poster.png");
    r = RunCli(std::string("batch in -o out --json ") + kSmall, dir);
    status = StatusByName(Summary(r));
    EXPECT_EQ(status["s03/run.mkv"], "rendered");
    EXPECT_EQ(status["throw.mkv"], "rendered");
    EXPECT_EQ(status["s01/01_01.mkv"], "skipped");
    // Other settings redo every clip.
    r = RunCli("batch in -o out --json --width 64 --height 48 --lossless", dir);
    status = StatusByName(Summary(r));
    EXPECT_EQ(status["s01/01_01.mkv"], "rendered");
}

// Waits until `ready` holds (up to 60 s).
bool WaitUntil(const std::function<bool()>& ready) {
    for (int i = 0; i < 6000; ++i) {
        if (ready()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

bool AnyTempFile(const std::string& dir) {
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
    }
    return false;
}

pid_t StartBatch(const std::string& dir, const std::string& args) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(dir.c_str()) != 0) _exit(99);
        freopen("/dev/null", "w", stderr);
        execl("/bin/sh", "sh", "-c", (std::string("exec '") + MOCAP_BINARY + "' " + args).c_str(),
              nullptr);
        _exit(98);
    }
    return pid;
}

// SIGKILL while a clip's output is half written, and again later; the re-run ends with every
// output equal to an uninterrupted batch's, and no temporary file or stray output left.
TEST(Batch, KilledAtAnyMomentAndReRunLosesAndDuplicatesNothing) {
    const std::string dir = testing::ScratchDir("batch_killed");
    MakeTree(dir);
    const std::string args = std::string("batch in -o out -q ") + kSmall;
    ASSERT_EQ(RunCli(std::string("batch in -o clean -q ") + kSmall, dir).exit_code, 7);
    // Killed while the first temporary output exists, then after the first clip's record.
    for (const auto& ready : std::vector<std::function<bool()>>{
             [&] { return AnyTempFile(dir + "/out"); },
             [&] { return fs::exists(dir + "/out/s01/01_01.mkv.batch.json"); }}) {
        const pid_t pid = StartBatch(dir, args);
        ASSERT_GT(pid, 0);
        WaitUntil(ready);
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
    }
    const RunResult r = RunCli(args + " --json", dir);
    EXPECT_EQ(r.exit_code, 7) << r.err;
    EXPECT_FALSE(AnyTempFile(dir + "/out"));
    std::set<std::string> clean_names, names;
    for (const auto& [name, bytes] : Files(dir + "/clean")) clean_names.insert(name);
    for (const auto& [name, bytes] : Files(dir + "/out")) names.insert(name);
    EXPECT_EQ(names, clean_names);
    ExpectSameFrames(dir + "/clean", dir + "/out");
    const auto clean = Files(dir + "/clean");
    for (const auto& [name, bytes] : Files(dir + "/out")) {
        if (fs::path(name).extension() == ".png") {
            EXPECT_EQ(bytes, clean.at(name)) << name;
        }
    }
}

TEST(Batch, ShardsAreDisjointAndCoverTheList) {
    const std::string dir = testing::ScratchDir("batch_shards");
    MakeTree(dir);
    const RunResult all = RunCli("batch in -o out --list", dir);
    ASSERT_EQ(all.exit_code, 0) << all.err;
    std::multiset<std::string> whole, union_of_shards;
    std::istringstream lines(all.out);
    for (std::string line; std::getline(lines, line);) whole.insert(line);
    EXPECT_EQ(whole.size(), 6u);
    for (int k = 1; k <= 4; ++k) {
        const RunResult r =
            RunCli("batch in -o out --list --shard " + std::to_string(k) + "/4", dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        std::istringstream shard(r.out);
        for (std::string line; std::getline(shard, line);) union_of_shards.insert(line);
    }
    EXPECT_EQ(union_of_shards, whole);
    EXPECT_EQ(RunCli("batch in -o out --list --shard 5/4", dir).exit_code, 2);
    EXPECT_EQ(RunCli("batch in --list", dir).exit_code, 2);  // a folder needs -o
}

// Parts rendered apart (as a Slurm array's tasks) and joined equal one render, frame for frame;
// H.264 parts joined have the same frame count and timestamps.
TEST(Batch, ChunksJoinedEqualOneRender) {
    const std::string dir = testing::ScratchDir("batch_chunks");
    MakeTree(dir);
    fs::remove_all(dir + "/in/s02");
    fs::remove_all(dir + "/in/s03");
    ASSERT_EQ(RunCli(std::string("batch in -o whole -q ") + kSmall + " --gop 7", dir).exit_code, 0);
    for (int k = 1; k <= 3; ++k) {
        const RunResult r = RunCli(
            "batch in -o parts -q --chunk " + std::to_string(k) + "/3 " + kSmall + " --gop 7", dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    RunResult r = RunCli(std::string("batch in -o parts -q --join 3 ") + kSmall + " --gop 7", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameFrames(dir + "/whole", dir + "/parts");
    EXPECT_FALSE(fs::exists(dir + "/parts/throw.mkv.parts"));  // joined: the parts are gone
    // A missing part fails its clip, naming the part.
    r = RunCli(std::string("batch in -o parts2 -q --chunk 1/2 ") + kSmall, dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    r = RunCli(std::string("batch in -o parts2 --join 2 ") + kSmall, dir);
    EXPECT_EQ(r.exit_code, 7);
    EXPECT_NE(r.err.find("part 2 of 2 is missing"), std::string::npos) << r.err;
    // H.264.
    const std::string h264 = "--width 96 --height 64 --encoder-threads 1 --gop 10";
    ASSERT_EQ(RunCli("batch in -o h_whole -q " + h264, dir).exit_code, 0);
    for (int k = 1; k <= 2; ++k) {
        ASSERT_EQ(RunCli("batch in -o h_parts -q --chunk " + std::to_string(k) + "/2 " + h264, dir)
                      .exit_code,
                  0);
    }
    ASSERT_EQ(RunCli("batch in -o h_parts -q --join 2 " + h264, dir).exit_code, 0);
    const auto whole = testing::DecodeVideo(dir + "/h_whole/throw.mp4", false);
    const auto joined = testing::DecodeVideo(dir + "/h_parts/throw.mp4", false);
    EXPECT_EQ(whole.pts_s, joined.pts_s);
    EXPECT_EQ(whole.key_frame, joined.key_frame);
}

TEST(Batch, ManifestClipsWithTheirOwnSettingsAndErrors) {
    const std::string dir = testing::ScratchDir("batch_manifest");
    MakeTree(dir);
    std::ofstream(dir + "/m.toml") << R"(title = "Test clips"
[defaults.output]
width = 96
height = 64
lossless = true

[[clip]]
skeleton = "in/skeleton.asf"
motion = "in/throw.amc"
output = "slow/throw.mkv"
[clip.warp]
steps = [{ speed = 0.5 }]

[[clip]]
skeleton = "in/skeleton.asf"
motion = "in/missing.amc"
output = "missing.mkv"

[[clip]]
skeleton = "in/skeleton.asf"
motion = "in/s03/run.amc"
output = "run.mkv"
ball = false
)";
    const RunResult r = RunCli("batch m.toml -o out --json --gallery", dir);
    EXPECT_EQ(r.exit_code, 7) << r.err;
    const auto summary = Summary(r);
    const auto status = StatusByName(summary);
    EXPECT_EQ(status.at("slow/throw.mkv"), "rendered");
    EXPECT_EQ(status.at("missing.mkv"), "failed");
    EXPECT_EQ(status.at("run.mkv"), "rendered");
    EXPECT_NE(summary["clips"][1]["error"].get<std::string>().find("in/missing.amc"),
              std::string::npos);
    const auto record = nlohmann::json::parse(Slurp(dir + "/out/slow/throw.mkv.batch.json"));
    EXPECT_EQ(record["facts"]["warp"], "speed 0.5");
    EXPECT_EQ(record["facts"]["width"], 96);
    const std::string page = Slurp(dir + "/out/index.html");
    EXPECT_NE(page.find("<title>Test clips</title>"), std::string::npos);
    EXPECT_NE(page.find("src=\"slow/throw.poster.png\""), std::string::npos);
    EXPECT_NE(page.find("failed: "), std::string::npos);
}

TEST(Batch, RenderChunkSplitsOnKeyFrames) {
    const std::string dir = testing::ScratchDir("batch_render_chunk");
    const std::string clip = testing::DataDir() + "/skeleton.asf " + testing::DataDir() +
                             "/throw.amc --width 96 --height 64 -q --json ";
    RunResult r = RunCli("render " + clip + "-o a.mp4 --gop 30 --chunk 2/3", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto json = nlohmann::json::parse(r.out);
    EXPECT_EQ(json["frames"].get<int>() % 30, 0);
    EXPECT_EQ(testing::DecodeVideo(dir + "/a.mp4", false).key_frame.front(), true);
    r = RunCli("render " + clip + "-o a.png --frame 3 --chunk 1/2", dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("chunk splits a video or an image sequence"), std::string::npos) << r.err;
    r = RunCli("render " + clip + "-o a.mp4 --chunk 9/9", dir);  // 3 GOPs of 60 frames
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("chunk 9/9 has no frames"), std::string::npos) << r.err;
}

// What a hostile tree or output folder holds is refused per clip, before anything is written,
// and nothing of the user's is touched: a record that is a link to an input, a FIFO or device as
// an input, a poster another clip writes, names with pattern characters, names too long for
// the files beside them, a file that only looks like a temporary.
TEST(Batch, HostileFilesFailTheirClipAndTouchNothingElse) {
    const std::string dir = testing::ScratchDir("batch_hostile");
    const std::string data = testing::DataDir();
    Copy(data + "/skeleton.asf", dir + "/in/skeleton.asf");
    Copy(data + "/run.amc", dir + "/in/run.amc");
    Copy(data + "/run.amc", dir + "/in/hash#1.amc");
    Copy(data + "/run.amc", dir + "/in/pct%41.amc");
    Copy(data + "/run.amc", dir + "/in/" + std::string(245, 'l') + ".amc");
    fs::create_directories(dir + "/out");
    fs::create_symlink("../in/run.amc", dir + "/out/run.mkv.batch.json");
    std::ofstream(dir + "/out/.run.mkv.tmp-backup") << "precious\n";
    const std::string run_amc = Slurp(dir + "/in/run.amc");
    RunResult r = RunCli(std::string("batch in -o out --json ") + kSmall, dir);
    EXPECT_EQ(r.exit_code, 7) << r.err;
    auto status = StatusByName(Summary(r));
    EXPECT_EQ(status["run.mkv"], "failed");
    EXPECT_NE(r.err.find("run.mkv.batch.json: is not a regular file"), std::string::npos) << r.err;
    EXPECT_EQ(Slurp(dir + "/in/run.amc"), run_amc);  // the link's target, an input, is intact
    EXPECT_FALSE(fs::exists(dir + "/out/run.mkv"));  // the clip failed whole
    EXPECT_EQ(Slurp(dir + "/out/.run.mkv.tmp-backup"), "precious\n");
    EXPECT_EQ(status["hash#1.mkv"], "rendered");
    EXPECT_EQ(status["pct%41.mkv"], "rendered");
    EXPECT_TRUE(fs::exists(dir + "/out/hash_1.poster.png"));
    EXPECT_TRUE(fs::exists(dir + "/out/pct_41.sheet.png"));
    EXPECT_EQ(status[std::string(245, 'l') + ".mkv"], "failed");
    EXPECT_NE(r.err.find("over the 255 a file name may have"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/out/" + std::string(245, 'l') + ".mkv"));

    // A manifest: inputs that are a FIFO or a device fail at once (no hang, no read of
    // /dev/zero); a poster two clips would write fails the second.
    ASSERT_EQ(mkfifo((dir + "/fifo.amc").c_str(), 0644), 0);
    std::ofstream(dir + "/m.toml") << R"([defaults.output]
width = 96
height = 64
[[clip]]
skeleton = "in/skeleton.asf"
motion = "fifo.amc"
output = "f.mp4"
[[clip]]
skeleton = "in/skeleton.asf"
motion = "/dev/zero"
output = "z.mp4"
[[clip]]
skeleton = "in/skeleton.asf"
motion = "in/run.amc"
output = "a.mp4"
[[clip]]
skeleton = "in/skeleton.asf"
motion = "in/run.amc"
output = "a.mov"
)";
    r = RunCli("batch m.toml -o mout --json", dir, "timeout 60");
    EXPECT_EQ(r.exit_code, 7) << r.err;
    status = StatusByName(Summary(r));
    EXPECT_EQ(status["f.mp4"], "failed");
    EXPECT_EQ(status["z.mp4"], "failed");
    EXPECT_EQ(status["a.mp4"], "rendered");
    EXPECT_EQ(status["a.mov"], "failed");
    EXPECT_NE(r.err.find("fifo.amc: is a FIFO"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("its file 'mout/a.poster.png' is also a.mp4's"), std::string::npos)
        << r.err;
}

TEST(Batch, CommandLineAndOutputFolderErrors) {
    const std::string dir = testing::ScratchDir("batch_errors");
    MakeTree(dir);
    std::ofstream(dir + "/afile") << "x\n";
    RunResult r = RunCli("batch in -o afile", dir);
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_EQ(r.err, "error: afile: is not a folder (expected the folder the outputs go to)\n");
    EXPECT_EQ(RunCli("batch missing -o out", dir).exit_code, 3);
    EXPECT_EQ(RunCli("batch in -o out --gallery --shard 1/2", dir).exit_code, 2);
    EXPECT_EQ(RunCli("batch in -o out --chunk 1/2 --join 2", dir).exit_code, 2);
    EXPECT_EQ(RunCli("batch in -o out --shard 0/2", dir).exit_code, 2);
    EXPECT_EQ(RunCli("batch in -o out --crf 99", dir).exit_code, 2);  // a bad flag fails once
}

// A part rendered again after its clip was joined (a requeued Slurm task) does nothing, and
// leaves no parts behind.
TEST(Batch, APartAfterTheJoinIsANoOp) {
    const std::string dir = testing::ScratchDir("batch_requeued_part");
    Copy(testing::DataDir() + "/skeleton.asf", dir + "/in/skeleton.asf");
    Copy(testing::DataDir() + "/run.amc", dir + "/in/run.amc");
    for (const char* step : {"--chunk 1/2", "--chunk 2/2", "--join 2", "--chunk 1/2"}) {
        ASSERT_EQ(RunCli(std::string("batch in -o out -q ") + step + " " + kSmall, dir).exit_code,
                  0)
            << step;
    }
    EXPECT_FALSE(fs::exists(dir + "/out/run.mkv.parts"));
    EXPECT_TRUE(fs::exists(dir + "/out/run.mkv"));
}

}  // namespace
}  // namespace mocap::app
