// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/file_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.h"

namespace mocap::core {
namespace {

namespace fs = std::filesystem;

using testing::Slurp;

int CountEntries(const std::string& dir) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

TEST(ReadTextFile, Failures) {
    const std::string dir = testing::ScratchDir("read_text_file");
    {
        auto r = ReadTextFile(dir + "/missing.asf");
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().kind(), ErrorKind::kInput);
        EXPECT_NE(r.error().ToString().find("missing.asf: cannot open"), std::string::npos);
    }
    {
        auto r = ReadTextFile(dir);
        ASSERT_FALSE(r);
        EXPECT_NE(r.error().message().find("not a regular file"), std::string::npos);
    }
    {
        std::ofstream(dir + "/big.txt") << std::string(100, 'x');
        auto r = ReadTextFile(dir + "/big.txt", 99);
        ASSERT_FALSE(r);
        EXPECT_NE(r.error().message().find("over the limit"), std::string::npos);
        auto ok = ReadTextFile(dir + "/big.txt", 100);
        ASSERT_TRUE(ok);
        EXPECT_EQ(ok->size(), 100u);
    }
}

TEST(OutputFile, CommitWritesTheTargetAndLeavesNoTemporary) {
    const std::string dir = testing::ScratchDir("output_commit");
    auto out = OutputFile::Create(dir + "/result.csv");
    ASSERT_TRUE(out);
    out->Write("hello\n");
    // Until the commit, the target does not exist.
    EXPECT_FALSE(fs::exists(dir + "/result.csv"));
    ASSERT_TRUE(out->Commit());
    EXPECT_EQ(Slurp(dir + "/result.csv"), "hello\n");
    EXPECT_EQ(CountEntries(dir), 1);
}

TEST(OutputFile, AbandonedOutputKeepsThePreviousFile) {
    const std::string dir = testing::ScratchDir("output_abandon");
    std::ofstream(dir + "/result.csv") << "good old data\n";
    {
        auto out = OutputFile::Create(dir + "/result.csv");
        ASSERT_TRUE(out);
        out->Write("half a new fi");
        // Destroyed without Commit(): a failed run.
    }
    EXPECT_EQ(Slurp(dir + "/result.csv"), "good old data\n");
    EXPECT_EQ(CountEntries(dir), 1);
}

TEST(OutputFile, RefusesToOverwriteAnInput) {
    const std::string dir = testing::ScratchDir("output_input");
    std::ofstream(dir + "/clip.amc") << "1\n";
    const std::string inputs[] = {dir + "/clip.amc"};
    auto out = OutputFile::Create(dir + "/./clip.amc", inputs);
    ASSERT_FALSE(out);
    EXPECT_EQ(out.error().kind(), ErrorKind::kOutput);
    EXPECT_NE(out.error().message().find("same file as the input"), std::string::npos);
    EXPECT_EQ(Slurp(dir + "/clip.amc"), "1\n");
}

TEST(OutputFile, MissingDirectoryIsAnError) {
    const std::string dir = testing::ScratchDir("output_missing_dir");
    auto out = OutputFile::Create(dir + "/no/such/dir/out.csv");
    ASSERT_FALSE(out);
    EXPECT_NE(out.error().message().find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace mocap::core
