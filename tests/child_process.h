// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The mocap-render binary run as a child process, for tests that signal it while it works.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace mocap::testing {

// `mocap-render ARGS...` with standard input and output on /dev/null and standard error to the
// file `err`; killed and reaped if the test ends (or fails) before waiting for it.
class ChildProcess {
  public:
    ChildProcess(std::vector<std::string> args, const std::string& err) {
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
    ~ChildProcess() {
        if (pid_ > 0 && !reaped_) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    bool started() const { return pid_ > 0; }
    bool Signal(int signal) const { return kill(pid_, signal) == 0; }

    // Polls every 10 ms until `ready` holds, with no deadline of its own (the CTest timeout
    // bounds it); false if the process exits first.
    bool WaitFor(const std::function<bool()>& ready) {
        while (!ready()) {
            if (waitpid(pid_, nullptr, WNOHANG) != 0) {
                reaped_ = true;
                return false;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return true;
    }

    // After Signal(SIGSTOP): waits until every thread of it has stopped.
    bool WaitStopped() {
        int status = 0;
        if (waitpid(pid_, &status, WUNTRACED) != pid_) return false;
        reaped_ = !WIFSTOPPED(status);
        return !reaped_;
    }

    // Waits for the exit; the exit status, or -1 when a signal killed it.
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

}  // namespace mocap::testing
