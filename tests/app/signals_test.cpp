// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// SIGINT and SIGTERM in `joints` and `warp`: the run stops between frames, exits with 130, removes
// its temporary file and keeps the file that was under the output name. Bound by events, not
// seconds: the signal is sent once the temporary file holds data.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "test_support.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

// True once a temporary output file in `dir` holds data (the run is writing frames).
bool Writing(const std::string& dir) {
    for (const auto& temp : testing::TempFilesIn(dir)) {
        std::error_code ec;
        if (fs::file_size(temp, ec) > 0 && !ec) return true;
    }
    return false;
}

// Runs `command` on the demo clip at 10^-4 speed (4.8 M output frames, gigabytes: far longer
// than it runs before the signal) into DIR/NAME over a previous file, sends `signal` once the
// temporary file holds data, and checks the outcome.
void InterruptedRunLeavesNothing(const std::string& command, const std::string& name, int signal,
                                 const std::string& signal_name) {
    const std::string dir = testing::ScratchDir("signals_" + command + "_" + signal_name);
    const std::string out = dir + "/" + name;
    const std::string err = dir + "/stderr.txt";
    std::ofstream(out) << "previous";
    testing::ChildProcess child({command, testing::DataDir() + "/skeleton.asf",
                                 testing::DataDir() + "/run.amc", "--speed", "0.0001", "-o", out},
                                err);
    ASSERT_TRUE(child.started());
    ASSERT_TRUE(child.WaitFor([&] { return Writing(dir); })) << testing::Slurp(err);
    ASSERT_TRUE(child.Signal(signal));
    EXPECT_EQ(child.Wait(), 130);
    const std::string message = testing::Slurp(err);
    EXPECT_NE(message.find("error: interrupted by " + signal_name + " at frame "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("; no output was kept"), std::string::npos) << message;
    EXPECT_EQ(testing::Slurp(out), "previous");
    EXPECT_TRUE(testing::TempFilesIn(dir).empty());
}

TEST(Signals, InterruptedJointsLeavesNothingAndKeepsThePriorFile) {
    InterruptedRunLeavesNothing("joints", "joints.csv", SIGINT, "SIGINT");
}

TEST(Signals, TerminatedJointsLeavesNothingAndKeepsThePriorFile) {
    InterruptedRunLeavesNothing("joints", "joints.csv", SIGTERM, "SIGTERM");
}

TEST(Signals, InterruptedWarpLeavesNothingAndKeepsThePriorFile) {
    InterruptedRunLeavesNothing("warp", "warped.amc", SIGINT, "SIGINT");
}

TEST(Signals, TerminatedWarpLeavesNothingAndKeepsThePriorFile) {
    InterruptedRunLeavesNothing("warp", "warped.amc", SIGTERM, "SIGTERM");
}

}  // namespace
}  // namespace mocap
