// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `golden check|update` as a user runs it, through the real binary on the demo clip: update
// then check passes; a changed render fails, naming the renderers; stale frames go on update;
// a golden not made yet fails; concurrent updates of different goldens keep every record; a
// manifest's clips are goldens named by their outputs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <string>

#include "compare/golden_store.h"
#include "test_support.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;
using testing::RunCli;

std::string Clip(const char* motion) {
    return fmt::format("'{0}/skeleton.asf' '{0}/{1}.amc' --width 160 --height 90 --ball -q",
                       testing::DataDir(), motion);
}

class GoldenCommand : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = testing::ScratchDir(fmt::format(
            "golden_{}", ::testing::UnitTest::GetInstance()->current_test_info()->name()));
    }
    testing::RunResult Golden(const std::string& action, const std::string& args) {
        return RunCli(fmt::format("golden {} {} --goldens '{}/g'", action, args, dir_), dir_);
    }
    std::string dir_;
};

TEST_F(GoldenCommand, UpdateThenCheckPasses) {
    const auto update = Golden("update", Clip("throw") + " --frames 50:53");
    ASSERT_EQ(update.exit_code, 0) << update.err;
    EXPECT_EQ(update.out, "golden throw: updated (3 frames, 3 changed)\n");
    for (const char* f : {"throw.0050.png", "throw.0051.png", "throw.0052.png", "goldens.toml"}) {
        EXPECT_TRUE(fs::exists(dir_ + "/g/" + f)) << f;
    }
    auto index = compare::ReadGoldenIndex(dir_ + "/g");
    ASSERT_TRUE(index) << index.error().ToString();
    ASSERT_TRUE(index->goldens.at("throw").record);
    EXPECT_EQ(index->goldens.at("throw").record->frames, 3);
    EXPECT_NE(index->goldens.at("throw").record->renderer, "");
    const auto check = Golden("check", Clip("throw") + " --frames 50:53");
    EXPECT_EQ(check.exit_code, 0) << check.err;
    EXPECT_EQ(check.out, "golden throw: PASS (3 frames)\n");
    // Updating again changes nothing, not even the record.
    const std::string toml = testing::Slurp(dir_ + "/g/goldens.toml");
    EXPECT_EQ(Golden("update", Clip("throw") + " --frames 50:53").out,
              "golden throw: unchanged (3 frames)\n");
    EXPECT_EQ(testing::Slurp(dir_ + "/g/goldens.toml"), toml);
}

TEST_F(GoldenCommand, AChangedRenderFailsNamingTheRenderers) {
    ASSERT_EQ(Golden("update", Clip("throw") + " --frame 50").exit_code, 0);
    const auto check =
        Golden("check", Clip("throw") + " --frame 50 --sky dusk --junit '" + dir_ + "/r.xml'");
    EXPECT_EQ(check.exit_code, 1) << check.err;
    EXPECT_NE(check.out.find("golden throw: FAILURE (1 of 1 frames)"), std::string::npos)
        << check.out;
    EXPECT_NE(check.out.find("  rendered by llvmpipe"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("  goldens by  llvmpipe"), std::string::npos) << check.out;
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file((dir_ + "/r.xml").c_str()));
    EXPECT_EQ(doc.child("testsuites").child("testsuite").attribute("name").as_string(),
              std::string("throw"));
    EXPECT_EQ(doc.child("testsuites").attribute("failures").as_int(), 1);
    // The folder's thresholds apply: loose enough, the same render passes.
    std::ofstream(dir_ + "/g/goldens.toml", std::ios::app)
        << "[goldens.\"throw\".thresholds]\nfailpercent = 100\nhardfail = 1\n";
    EXPECT_EQ(Golden("check", Clip("throw") + " --frame 50 --sky dusk").exit_code, 0);
}

TEST_F(GoldenCommand, AGoldenNotMadeYetFails) {
    fs::create_directories(dir_ + "/g");
    const auto check = Golden("check", Clip("run") + " --frame 3");
    EXPECT_EQ(check.exit_code, 1) << check.err;
    EXPECT_NE(check.out.find("no golden in"), std::string::npos) << check.out;
}

TEST_F(GoldenCommand, UpdateRemovesFramesTheGoldenNoLongerHas) {
    ASSERT_EQ(Golden("update", Clip("throw") + " --frames 50:53").exit_code, 0);
    const auto update = Golden("update", Clip("throw") + " --frames 50:52");
    ASSERT_EQ(update.exit_code, 0) << update.err;
    EXPECT_EQ(update.out, "golden throw: updated (2 frames, 1 changed)\n");
    EXPECT_FALSE(fs::exists(dir_ + "/g/throw.0052.png"));
    const auto check = Golden("check", Clip("throw") + " --frames 50:53");
    EXPECT_EQ(check.exit_code, 1);
    EXPECT_NE(check.out.find("frame 52: extra"), std::string::npos) << check.out;
}

TEST_F(GoldenCommand, ConcurrentUpdatesKeepEveryRecord) {
    fs::create_directories(dir_ + "/g");
    std::string script = "set -e; pids=;";
    for (int i = 0; i < 4; ++i) {
        script += fmt::format(
            " '{}' golden update {} --frame {} --goldens '{}/g' --name g{} & pids=\"$pids $!\";",
            MOCAP_BINARY, Clip("run"), 2 + i, dir_, i);
    }
    script += " for p in $pids; do wait $p; done";
    std::ofstream(dir_ + "/updates.sh") << script << "\n";
    ASSERT_EQ(std::system(fmt::format("bash '{}/updates.sh' > /dev/null", dir_).c_str()), 0);
    auto index = compare::ReadGoldenIndex(dir_ + "/g");
    ASSERT_TRUE(index) << index.error().ToString();
    for (int i = 0; i < 4; ++i) {
        const std::string name = fmt::format("g{}", i);
        EXPECT_TRUE(index->goldens.count(name) && index->goldens.at(name).record) << name;
        EXPECT_TRUE(fs::exists(dir_ + "/g/" + name + ".png")) << name;
    }
}

TEST_F(GoldenCommand, AManifestsClipsAreGoldensNamedByTheirOutputs) {
    std::ofstream(dir_ + "/m.toml") << fmt::format(
        "[defaults.output]\nwidth = 160\nheight = 90\nframe = 4\n"
        "[[clip]]\nskeleton = \"{0}/skeleton.asf\"\nmotion = \"{0}/throw.amc\"\noutput = "
        "\"clips/throw.mp4\"\n"
        "[[clip]]\nskeleton = \"{0}/skeleton.asf\"\nmotion = \"{0}/run.amc\"\n",
        testing::DataDir());
    const auto update = Golden("update", "'" + dir_ + "/m.toml' -q");
    ASSERT_EQ(update.exit_code, 0) << update.err;
    EXPECT_EQ(update.out,
              "golden clips/throw: updated (1 frame, 1 changed)\ngolden run: updated (1 frame, 1 "
              "changed)\n");
    EXPECT_TRUE(fs::exists(dir_ + "/g/clips/throw.png"));
    EXPECT_TRUE(fs::exists(dir_ + "/g/run.png"));
    EXPECT_EQ(Golden("check", "'" + dir_ + "/m.toml' -q").exit_code, 0);
}

}  // namespace
}  // namespace mocap
