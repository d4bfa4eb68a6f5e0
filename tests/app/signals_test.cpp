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

#include "test_support.h"

extern char** environ;

namespace mocap {
namespace {

namespace fs = std::filesystem;

// `mocap-render ARGS...` as a child, stdout and stdin on /dev/null, stderr to `err`; killed and
// reaped if the test ends before waiting for it.
class Child {
  public:
    Child(std::vector<std::string> args, const std::string& err) {
        args.insert(args.begin(), MOCAP_BINARY);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t files;
        posix_spawn_file_actions_init(&files);
        posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
        posix_spawn_file_actions_addopen(&files, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        if (posix_spawn(&pid_, MOCAP_BINARY, &files, nullptr, argv.data(), environ) != 0) pid_ = 0;
        posix_spawn_file_actions_destroy(&files);
    }
    ~Child() {
        if (pid_ > 0 && !reaped_) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    bool started() const { return pid_ > 0; }
    bool Signal(int signal) const { return kill(pid_, signal) == 0; }

    // Polls until `ready` holds (the CTest timeout bounds it); false if the child exits first.
    template <typename Ready>
    bool WaitFor(Ready ready) {
        while (!ready()) {
            if (waitpid(pid_, nullptr, WNOHANG) != 0) {
                reaped_ = true;
                return false;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return true;
    }

    // The exit status, or -1 when a signal killed it.
    int Wait() {
        int status = 0;
        const bool exited = waitpid(pid_, &status, 0) == pid_;
        reaped_ = exited;
        return exited && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

  private:
    pid_t pid_ = 0;
    bool reaped_ = false;
};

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
    Child child({command, testing::DataDir() + "/skeleton.asf", testing::DataDir() + "/run.amc",
                 "--speed", "0.0001", "-o", out},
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
