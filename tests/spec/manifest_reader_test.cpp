// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Batch manifests: clips read as scenes over the defaults, each clip's errors its own.
#include "spec/manifest_reader.h"

#include <gtest/gtest.h>

#include <string>

#include "spec/scene_reader.h"

namespace mocap::spec {
namespace {

Manifest Read(const std::string& text, std::optional<std::string> out = std::nullopt) {
    auto manifest = ReadManifestText(text, "dir/m.toml", out);
    EXPECT_TRUE(manifest) << manifest.error().ToString();
    return manifest ? *manifest : Manifest{};
}

std::string ErrorOf(const std::string& text) {
    auto manifest = ReadManifestText(text, "m.toml", std::nullopt);
    return manifest ? std::string("(read)") : manifest.error().ToString();
}

TEST(Manifest, ClipsReadTheirSettingsOverTheDefaults) {
    const Manifest m = Read(R"(title = "Previews"
[defaults]
ball = false
[defaults.output]
width = 640
height = 360
[defaults.warp]
steps = [{ speed = 0.5 }]

[[clip]]
skeleton = "s/01.asf"
motion = "s/01_01.amc"
output = "01/01_01.mp4"

[[clip]]
skeleton = "walk.bvh"
ball = true
[clip.output]
height = 480
[clip.warp]
steps = [{ reverse = true }]
)");
    EXPECT_EQ(m.title, "Previews");
    ASSERT_EQ(m.clips.size(), 2u);
    const RenderSpec& a = m.clips[0].spec;
    ASSERT_FALSE(m.clips[0].error);
    EXPECT_EQ(a.actors[0].skeleton_path, "dir/s/01.asf");
    EXPECT_EQ(a.actors[0].motion_path, "dir/s/01_01.amc");
    EXPECT_EQ(a.output.path, "dir/01/01_01.mp4");
    EXPECT_EQ(a.output.width, 640);
    EXPECT_EQ(a.output.height, 360);
    EXPECT_FALSE(a.actors[0].ball.On());
    ASSERT_EQ(a.actors[0].warp.steps.size(), 1u);
    EXPECT_EQ(a.actors[0].warp.steps[0].speed, 0.5);
    // The second clip: its own values over the defaults; its steps replace theirs; its output
    // the motion's name with .mp4.
    const RenderSpec& b = m.clips[1].spec;
    ASSERT_FALSE(m.clips[1].error) << m.clips[1].error->ToString();
    EXPECT_EQ(b.output.width, 640);
    EXPECT_EQ(b.output.height, 480);
    EXPECT_TRUE(b.actors[0].ball.On());
    ASSERT_EQ(b.actors[0].warp.steps.size(), 1u);
    EXPECT_EQ(b.actors[0].warp.steps[0].kind, anim::WarpStep::Kind::kReverse);
    EXPECT_EQ(b.output.path, "dir/walk.mp4");
    EXPECT_NE(m.clips[0].settings_text, m.clips[1].settings_text);
}

TEST(Manifest, OutputsAreRelativeToTheOutputFolderWhenGiven) {
    const Manifest m =
        Read("[[clip]]\nskeleton = \"a.asf\"\nmotion = \"b.amc\"\noutput = \"x/b.mkv\"\n",
             std::string("/out"));
    ASSERT_EQ(m.clips.size(), 1u);
    EXPECT_EQ(m.clips[0].spec.output.path, "/out/x/b.mkv");
    EXPECT_EQ(m.clips[0].spec.actors[0].skeleton_path, "dir/a.asf");
}

TEST(Manifest, SeveralActorsPerClip) {
    const Manifest m = Read(R"([defaults.actor]
scale = 0.05
[[clip]]
output = "duet.mp4"
[[clip.actor]]
skeleton = "a.asf"
motion = "a.amc"
[[clip.actor]]
skeleton = "b.bvh"
offset = [1, 0, 0]
)");
    ASSERT_EQ(m.clips.size(), 1u);
    ASSERT_FALSE(m.clips[0].error) << m.clips[0].error->ToString();
    ASSERT_EQ(m.clips[0].spec.actors.size(), 2u);
    EXPECT_EQ(m.clips[0].spec.actors[1].load.scale, 0.05);
    EXPECT_EQ(m.clips[0].spec.actors[1].look.placement.offset_m.x(), 1.0);
}

TEST(Manifest, AClipsBadSettingIsItsOwnLocatedError) {
    const Manifest m = Read(R"([[clip]]
skeleton = "a.asf"
motion = "a.amc"
[clip.output]
widht = 640

[[clip]]
skeleton = "b.bvh"

[[clip]]
motion = "c.amc"

[[clip]]
skeleton = "d.bvh"
[clip.camera]
fov = 500
)");
    ASSERT_EQ(m.clips.size(), 4u);
    ASSERT_TRUE(m.clips[0].error);
    EXPECT_EQ(m.clips[0].error->ToString(),
              "dir/m.toml:5:1: unknown key 'widht' in [output] (did you mean 'width'?)");
    EXPECT_FALSE(m.clips[1].error);
    ASSERT_TRUE(m.clips[2].error);
    EXPECT_NE(m.clips[2].error->ToString().find("needs skeleton"), std::string::npos);
    ASSERT_TRUE(m.clips[3].error);
    EXPECT_NE(m.clips[3].error->ToString().find("dir/m.toml:16:7:"), std::string::npos)
        << m.clips[3].error->ToString();
}

TEST(Manifest, WhatIsNotAManifestIsOneLocatedError) {
    EXPECT_EQ(ErrorOf("[clips]\n"),
              "m.toml:1:2: 'clips' is not a manifest's (expected title = "
              "\"...\", [defaults] and [[clip]] tables)");
    EXPECT_EQ(ErrorOf("title = \"x\"\n"),
              "m.toml: the manifest has no [[clip]] tables (expected one per clip, with "
              "skeleton, motion and output)");
    EXPECT_NE(ErrorOf("[[clip]\n").find("m.toml:1:"), std::string::npos);
    EXPECT_NE(ErrorOf("[[clip]]\nskeleton = \"a.bvh\"\nfoo = 1\n").find("(read)"),
              std::string::npos);  // a clip's unknown key is that clip's error
}

TEST(Manifest, UnknownClipKeyNamesWhatIsExpected) {
    const Manifest m = Read("[[clip]]\nskeleton = \"a.bvh\"\nfoo = 1\n");
    ASSERT_TRUE(m.clips[0].error);
    EXPECT_NE(m.clips[0].error->ToString().find("dir/m.toml:3:1: unknown key 'foo' (expected"),
              std::string::npos)
        << m.clips[0].error->ToString();
}

TEST(Manifest, TomlPaths) {
    EXPECT_TRUE(IsTomlPath("a.toml"));
    EXPECT_TRUE(IsTomlPath("A.TOML"));
    EXPECT_FALSE(IsTomlPath(".toml"));
    EXPECT_FALSE(IsTomlPath("dir"));
}

}  // namespace
}  // namespace mocap::spec
