// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Inline skeletons for the anim tests: ASF text built from a few bone lines, parsed with the real
// parser, built with scale 1 (file units = world units) unless told otherwise.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "anim/clip.h"
#include "anim/skeleton.h"

namespace mocap::anim::testing {

// One bone block. `axis` is "ax ay az ORDER"; `dof` may be empty.
inline std::string Bone(const std::string& name, const std::string& direction, double length,
                        const std::string& axis, const std::string& dof) {
    std::string s = " begin\n  name " + name + "\n  direction " + direction + "\n  length " +
                    std::to_string(length) + "\n  axis " + axis + "\n";
    if (!dof.empty()) s += "  dof " + dof + "\n";
    return s + " end\n";
}

inline std::string Asf(const std::string& bones, const std::string& hierarchy,
                       const std::string& root = "order TX TY TZ RX RY RZ\n axis XYZ\n") {
    return ":units\n length 1\n angle deg\n:root\n " + root + ":bonedata\n" + bones +
           ":hierarchy\n begin\n" + hierarchy + " end\n";
}

struct Built {
    RawSkeleton raw;
    Skeleton skeleton;
};

inline Built Build(const std::string& asf, double scale = 1.0) {
    auto raw = acclaim::ParseAsf(asf, "test.asf");
    EXPECT_TRUE(raw) << raw.error().ToString();
    auto skeleton = BuildSkeleton(*raw, scale);
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    return {std::move(*raw), std::move(*skeleton)};
}

inline Clip BuildAmc(const Built& b, const std::string& amc, double fps = 120.0) {
    auto motion = acclaim::ParseAmc(amc, "test.amc", b.raw);
    EXPECT_TRUE(motion) << motion.error().ToString();
    auto clip = BuildClip(b.skeleton, *motion, fps);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return std::move(*clip);
}

// A reference clip loaded from disk with everything the warp tests need.
struct Loaded {
    std::string name;
    RawSkeleton raw;
    RawMotion motion;
    Skeleton skeleton;
    Clip clip;
};

inline Loaded LoadFiles(const std::string& asf, const std::string& amc) {
    auto raw = acclaim::ReadAsfFile(asf);
    EXPECT_TRUE(raw) << raw.error().ToString();
    auto skeleton = BuildSkeleton(*raw, raw->DefaultScale());
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    auto motion = acclaim::ReadAmcFile(amc, *raw);
    EXPECT_TRUE(motion) << motion.error().ToString();
    auto clip = BuildClip(*skeleton, *motion);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return {amc, std::move(*raw), std::move(*motion), std::move(*skeleton), std::move(*clip)};
}

// Every reference clip (see ../shared/mocap/MANIFEST.md): skeleton and motion, relative to the
// reference folder.
struct ReferenceClipFiles {
    const char* asf;
    const char* amc;
};
inline constexpr ReferenceClipFiles kReferenceClips[] = {
    {"skeleton.asf", "running.amc"},
    {"skeleton.asf", "shoot.amc"},
    {"skeleton.asf", "walk.amc"},
    {"skeleton.asf", "punch_kick.amc"},
    {"cmu_07/07-walk.asf", "cmu_07/07_12-walk.amc"},
};

// Every reference clip in `dir`, loaded.
inline std::vector<Loaded> LoadReferenceClips(const std::string& dir) {
    std::vector<Loaded> clips;
    for (const auto& [asf, amc] : kReferenceClips) {
        clips.push_back(LoadFiles(dir + "/" + asf, dir + "/" + amc));
    }
    return clips;
}

}  // namespace mocap::anim::testing
