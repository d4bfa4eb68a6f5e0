// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Helpers shared by the test executables: where the reference clips and the project's own data
// are, scratch folders, and Eigen comparisons.
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace mocap::testing {

// The CMU reference clips: $MOCAP_REFERENCE_DATA if set, else the folder configured at build time
// (../shared/mocap beside the checkout). nullopt when that folder has no skeleton.asf.
inline std::optional<std::string> ReferenceDir() {
    const char* env = std::getenv("MOCAP_REFERENCE_DATA");
    const std::string dir = env && *env ? env : MOCAP_REFERENCE_DIR;
    if (!std::filesystem::exists(std::filesystem::path(dir) / "skeleton.asf")) return std::nullopt;
    return dir;
}

// True when MOCAP_REQUIRE_REFERENCE_DATA=1: the run expects the clips (CI sets it when the
// shared folder is provisioned), so a test that cannot find them fails instead of skipping.
inline bool ReferenceDataRequired() {
    const char* env = std::getenv("MOCAP_REQUIRE_REFERENCE_DATA");
    return env && std::string(env) == "1";
}

#define MOCAP_REQUIRE_REFERENCE_DIR(var)                                                         \
    const auto var##_opt = ::mocap::testing::ReferenceDir();                                     \
    if (!var##_opt && ::mocap::testing::ReferenceDataRequired())                                 \
        GTEST_FAIL() << "reference clips not found at " MOCAP_REFERENCE_DIR                      \
                        " or $MOCAP_REFERENCE_DATA, and MOCAP_REQUIRE_REFERENCE_DATA=1 expects " \
                        "them";                                                                  \
    if (!var##_opt)                                                                              \
        GTEST_SKIP() << "reference clips not found at " MOCAP_REFERENCE_DIR                      \
                        " (set MOCAP_REFERENCE_DATA to the folder holding skeleton.asf)";        \
    const std::string var = *var##_opt

inline std::string DataDir() { return MOCAP_DATA_DIR; }

// A fresh, empty folder under the build tree for one test.
inline std::string ScratchDir(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::path(MOCAP_TEST_TMP) / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

// The whole file as bytes (empty when missing).
inline std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// The temporary files (".NAME.tmp-...", see core/file_io.h) left in `dir`.
inline std::vector<std::string> TempFilesIn(const std::string& dir) {
    std::vector<std::string> found;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().filename().string().find(".tmp-") != std::string::npos) {
            found.push_back(e.path().string());
        }
    }
    return found;
}

struct RunResult {
    int exit_code = -1;  // -1 when killed by a signal
    std::string out;
    std::string err;
};

// Runs the mocap-render binary with `args` (already shell-quoted where needed) in `dir`, with
// standard input empty, capturing standard output and error. `prefix` runs before it in the
// same shell (e.g. "ulimit -f 64;").
inline RunResult RunCli(const std::string& args, const std::string& dir,
                        const std::string& prefix = "") {
    const std::string out = dir + "/stdout.txt";
    const std::string err = dir + "/stderr.txt";
    std::string cmd = "cd '" + dir + "' && " + prefix + " '" + MOCAP_BINARY + "' ";
    cmd += args + " >'" + out + "' 2>'" + err + "' </dev/null";
    const int status = std::system(cmd.c_str());
    RunResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

// A settings struct's Validate() failing in its own words: kUsage, no location, a message that
// holds `fragment` and names no command-line flag (the same values come from scene files).
template <typename Expected>
void ExpectDomainError(const Expected& valid, const std::string& fragment) {
    ASSERT_FALSE(valid) << fragment;
    EXPECT_EQ(valid.error().kind(), core::ErrorKind::kUsage);
    EXPECT_FALSE(valid.error().has_loc());
    const std::string& message = valid.error().message();
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find("--"), std::string::npos) << message;
}

inline ::testing::AssertionResult VecNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          double tol) {
    if ((a - b).cwiseAbs().maxCoeff() <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "(" << a.transpose() << ") vs (" << b.transpose() << "), tolerance " << tol;
}

// Equal as rotations (q and -q are the same rotation).
inline ::testing::AssertionResult QuatNear(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                           double tol) {
    const double d = std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
    if (d <= tol) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "(" << a.coeffs().transpose() << ") vs ("
                                         << b.coeffs().transpose() << "), tolerance " << tol;
}

// Runs `body` while writes past `bytes` in any file fail with EFBIG, as on a full disk
// (RLIMIT_FSIZE, with SIGXFSZ ignored as mocap-render's main ignores it), then lifts the limit;
// returns what `body` returns.
template <typename Body>
auto WithFileSizeLimit(rlim_t bytes, Body body) {
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit saved{};
    EXPECT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
    rlimit limited = saved;
    limited.rlim_cur = bytes;
    EXPECT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
    auto result = body();
    EXPECT_EQ(setrlimit(RLIMIT_FSIZE, &saved), 0);
    return result;
}

}  // namespace mocap::testing
