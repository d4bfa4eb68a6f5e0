// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Round trips through the BVH writer: every shared ASF/AMC clip written as BVH and read back,
// and every shared BVH written again and read back, puts every joint where it was, to 1e-6 of
// the body's height, in every frame.
#include "bvh/bvh_writer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "acclaim/amc_parser.h"
#include "acclaim/amc_writer.h"
#include "acclaim/asf_parser.h"
#include "acclaim/asf_writer.h"
#include "anim/clip.h"
#include "anim/euler_export.h"
#include "anim/forward_kinematics.h"
#include "anim/skeleton.h"
#include "bvh/bvh_parser.h"
#include "core/file_io.h"
#include "test_support.h"

namespace mocap::bvh {
namespace {

struct Loaded {
    anim::Skeleton skeleton;
    anim::Clip clip;
};

Loaded LoadAsfAmc(const std::string& asf, const std::string& amc) {
    auto raw = acclaim::ReadAsfFile(asf);
    EXPECT_TRUE(raw) << raw.error().ToString();
    auto skeleton = anim::BuildSkeleton(*raw, raw->DefaultScale());
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    auto motion = acclaim::ReadAmcFile(amc, *raw);
    EXPECT_TRUE(motion) << motion.error().ToString();
    auto clip = anim::BuildClip(*skeleton, *motion, 120.0);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return {std::move(*skeleton), std::move(*clip)};
}

// Reads a BVH text at `scale` metres per unit, Y up, as the file places it (no floor placing:
// that is the loader's, not the reader's).
Loaded LoadBvhText(const std::string& text, double scale) {
    auto file = ParseBvh(text, "written.bvh", UpAxis::kY);
    EXPECT_TRUE(file) << file.error().ToString();
    auto skeleton = anim::BuildSkeleton(file->skeleton, scale);
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    auto clip = anim::BuildClip(*skeleton, file->motion, 1.0 / file->frame_time_s);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return {std::move(*skeleton), std::move(*clip)};
}

std::string WriteBvh(const Loaded& in, const std::string& root_name = "root") {
    std::string text;
    BvhWriter writer(
        in.skeleton, in.clip.num_frames(), 1.0 / in.clip.fps(),
        [&](std::string_view chunk) { text += chunk; }, root_name);
    anim::LocalPose pose(in.skeleton);
    for (int f = 0; f < in.clip.num_frames(); ++f) {
        in.clip.GetFrame(in.skeleton, f, &pose);
        writer.WriteFrame(pose);
    }
    return text;
}

// Where bone `b` starts and, for a bone with no children, where it ends: the joints a BVH holds.
struct Joints {
    std::vector<math::Vec3> starts;
    std::vector<math::Vec3> leaf_ends;
};

// Every frame of `out` against `in`, matching bones by name: bone starts (joint positions) and
// the ends of `in`'s leaf bones (End Sites).
void ExpectSameJoints(const Loaded& in, const Loaded& out, double tolerance_m) {
    ASSERT_EQ(in.clip.num_frames(), out.clip.num_frames());
    EXPECT_NEAR(in.clip.fps(), out.clip.fps(), 1e-6);
    std::vector<bool> leaf(in.skeleton.num_bones(), true);
    for (int b = 1; b < in.skeleton.num_bones(); ++b) leaf[in.skeleton.parents()[b]] = false;
    std::vector<int> match(in.skeleton.num_bones(), 0);
    for (int b = 1; b < in.skeleton.num_bones(); ++b) {
        match[b] = out.skeleton.Find(in.skeleton.bone(b).name);
        ASSERT_GE(match[b], 0) << in.skeleton.bone(b).name;
    }
    anim::LocalPose pin(in.skeleton), pout(out.skeleton);
    anim::WorldPose win(in.skeleton), wout(out.skeleton);
    double worst = 0;
    for (int f = 0; f < in.clip.num_frames(); ++f) {
        in.clip.GetFrame(in.skeleton, f, &pin);
        out.clip.GetFrame(out.skeleton, f, &pout);
        anim::ForwardKinematics(in.skeleton, pin, &win);
        anim::ForwardKinematics(out.skeleton, pout, &wout);
        worst = std::max(worst, (win.positions[0] - wout.positions[0]).norm());
        for (int b = 1; b < in.skeleton.num_bones(); ++b) {
            const int o = match[b];
            const math::Vec3 start_in = win.positions[in.skeleton.parents()[b]];
            const math::Vec3 start_out = wout.positions[out.skeleton.parents()[o]];
            worst = std::max(worst, (start_in - start_out).norm());
            if (leaf[b]) worst = std::max(worst, (win.positions[b] - wout.positions[o]).norm());
        }
    }
    EXPECT_LT(worst, tolerance_m);
}

TEST(BvhWriter, AsfAmcClipsReadBackWithTheSameJoints) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const std::pair<const char*, const char*> clips[] = {
        {"skeleton.asf", "shoot.amc"},
        {"skeleton.asf", "running.amc"},
        {"skeleton.asf", "walk.amc"},
        {"skeleton.asf", "punch_kick.amc"},
        {"cmu_07/07-walk.asf", "cmu_07/07_12-walk.amc"},
    };
    for (const auto& [asf, amc] : clips) {
        SCOPED_TRACE(amc);
        const Loaded in = LoadAsfAmc(dir + "/" + asf, dir + "/" + amc);
        const std::string text = WriteBvh(in);
        const Loaded out = LoadBvhText(text, 1.0);  // the writer writes metres
        ExpectSameJoints(in, out, 1e-6 * anim::RestHeight(in.skeleton));
    }
}

// A BVH read in, built at its guessed unit and its Frame Time, as the file places it.
Loaded BuildLoaded(const BvhClip& file) {
    auto skeleton = anim::BuildSkeleton(file.skeleton, file.skeleton.DefaultScale());
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    auto clip = anim::BuildClip(*skeleton, file.motion, 1.0 / file.frame_time_s);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return {std::move(*skeleton), std::move(*clip)};
}

TEST(BvhWriter, SharedBvhFilesReadBackWithTheSameJoints) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const char* name : {"bvh/01_01.bvh", "bvh/walk_normal.bvh", "bvh/example.bvh"}) {
        SCOPED_TRACE(name);
        auto file = ReadBvhFile(dir + "/" + name);
        ASSERT_TRUE(file) << file.error().ToString();
        const Loaded in = BuildLoaded(*file);
        const Loaded out = LoadBvhText(WriteBvh(in, file->skeleton.name), 1.0);
        ExpectSameJoints(in, out, 1e-6 * anim::RestHeight(in.skeleton));
    }
}

// `in` (read from `raw`) written as ASF and AMC the way `convert x.bvh -o y.amc` writes them
// (WithAsfNames, WithDofsInAxisOrder, WriteAsf, EulerExporter, AmcWriter), and read back.
Loaded ThroughAsfAmc(const Loaded& in, const anim::RawSkeleton& raw,
                     const anim::RawMotion& motion) {
    auto renamed = acclaim::WithAsfNames(raw);
    EXPECT_TRUE(renamed) << renamed.error().ToString();
    const std::optional<anim::RawSkeleton> named = acclaim::WithDofsInAxisOrder(*renamed);
    auto dofs = anim::BuildSkeleton(*named, in.skeleton.scale());
    EXPECT_TRUE(dofs) << dofs.error().ToString();
    const std::string asf = acclaim::WriteAsf(*named, in.skeleton.scale(), "round trip");
    std::string amc;
    anim::RawMotion format;
    format.header = {":FULLY-SPECIFIED"};
    format.bone_order = motion.bone_order;
    format.layout = motion.layout;
    format.angles_in_degrees = true;
    acclaim::AmcWriter writer(*named, format, {}, [&](std::string_view chunk) { amc += chunk; });
    anim::EulerExporter exporter(*dofs, motion.layout, true);
    anim::LocalPose pose(in.skeleton);
    std::vector<double> row(static_cast<std::size_t>(motion.layout.channels_per_frame));
    for (int f = 0; f < in.clip.num_frames(); ++f) {
        in.clip.GetFrame(in.skeleton, f, &pose);
        exporter.Convert(pose, {}, row);
        writer.WriteFrame(f + 1, row);
    }
    writer.Finish();
    auto raw_back = acclaim::ParseAsf(asf, "written.asf");
    EXPECT_TRUE(raw_back) << raw_back.error().ToString();
    auto skeleton = anim::BuildSkeleton(*raw_back, raw_back->DefaultScale());
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    EXPECT_NEAR(skeleton->scale(), in.skeleton.scale(), 1e-12 * in.skeleton.scale());
    auto motion_back = acclaim::ParseAmc(amc, "written.amc", *raw_back);
    EXPECT_TRUE(motion_back) << motion_back.error().ToString();
    auto clip = anim::BuildClip(*skeleton, *motion_back, in.clip.fps());
    EXPECT_TRUE(clip) << clip.error().ToString();
    return {std::move(*skeleton), std::move(*clip)};
}

TEST(AsfAmcWriter, SharedBvhFilesReadBackAsAsfAmcAndAsBvhAgainWithTheSameJoints) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const char* name : {"bvh/01_01.bvh", "bvh/walk_normal.bvh", "bvh/example.bvh"}) {
        SCOPED_TRACE(name);
        auto file = ReadBvhFile(dir + "/" + name);
        ASSERT_TRUE(file) << file.error().ToString();
        const Loaded in = BuildLoaded(*file);
        const double tolerance = 1e-6 * anim::RestHeight(in.skeleton);
        // BVH -> AMC + ASF -> read back.
        const Loaded amc = ThroughAsfAmc(in, file->skeleton, file->motion);
        ExpectSameJoints(in, amc, tolerance);
        // BVH -> AMC -> BVH: the AMC's clip written as BVH again.
        ExpectSameJoints(in, LoadBvhText(WriteBvh(amc, file->skeleton.name), 1.0), tolerance);
    }
}

TEST(AsfAmcWriter, AsfSkeletonsReadBackAsTheSameSkeleton) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const char* name : {"skeleton.asf", "cmu_07/07-walk.asf"}) {
        SCOPED_TRACE(name);
        auto raw = acclaim::ReadAsfFile(dir + "/" + name);
        ASSERT_TRUE(raw) << raw.error().ToString();
        auto back = acclaim::ParseAsf(acclaim::WriteAsf(*raw, std::nullopt, "again"), "again.asf");
        ASSERT_TRUE(back) << back.error().ToString();
        EXPECT_EQ(back->length_unit, raw->length_unit);
        EXPECT_EQ(back->root_order, raw->root_order);
        ASSERT_EQ(back->bones.size(), raw->bones.size());
        for (std::size_t i = 0; i < raw->bones.size(); ++i) {
            const anim::RawBone& a = raw->bones[i];
            const anim::RawBone& b = back->bones[i];
            EXPECT_EQ(a.name, b.name);
            EXPECT_EQ(a.direction, b.direction) << a.name;
            EXPECT_EQ(a.length, b.length) << a.name;
            EXPECT_EQ(a.axis, b.axis) << a.name;
            EXPECT_EQ(a.axis_order, b.axis_order) << a.name;
            EXPECT_EQ(a.dofs, b.dofs) << a.name;
            EXPECT_EQ(a.parent, b.parent) << a.name;
            ASSERT_EQ(a.limits.size(), b.limits.size()) << a.name;
            for (std::size_t d = 0; d < a.limits.size(); ++d) {
                EXPECT_EQ(a.limits[d].lo, b.limits[d].lo) << a.name;
                EXPECT_EQ(a.limits[d].hi, b.limits[d].hi) << a.name;
            }
        }
    }
}

TEST(AsfAmcWriter, RotationDofsAreListedInTheirAxisOrder) {
    anim::RawSkeleton raw;
    raw.root_order = {anim::Channel::kTx, anim::Channel::kTy, anim::Channel::kTz,
                      anim::Channel::kRy, anim::Channel::kRx, anim::Channel::kRz};
    raw.root_axis_order = math::RotationOrder::kZXY;
    anim::RawBone bone;
    bone.name = "a";
    bone.parent = anim::RawBone::kRootParent;
    bone.axis_order = math::RotationOrder::kYZX;
    bone.dofs = {anim::Channel::kTx, anim::Channel::kRx, anim::Channel::kL, anim::Channel::kRz,
                 anim::Channel::kRy};
    bone.limits = {{0, 1}, {-10, 10}, {0, 2}, {-30, 30}, {-20, 20}};
    raw.bones.push_back(bone);
    const anim::RawSkeleton out = acclaim::WithDofsInAxisOrder(raw);
    using C = anim::Channel;
    EXPECT_EQ(out.root_order, (std::vector<C>{C::kTx, C::kTy, C::kTz, C::kRz, C::kRx, C::kRy}));
    EXPECT_EQ(out.bones[0].dofs, (std::vector<C>{C::kTx, C::kRy, C::kL, C::kRz, C::kRx}));
    EXPECT_EQ(out.bones[0].limits[1].hi, 20);
    EXPECT_EQ(out.bones[0].limits[2].hi, 2);
    EXPECT_EQ(out.bones[0].limits[3].hi, 30);
    EXPECT_EQ(out.bones[0].limits[4].hi, 10);
}

TEST(AsfAmcWriter, NamesWithSpacesAreJoinedAndClashesRefused) {
    anim::RawSkeleton raw;
    anim::RawBone bone;
    bone.name = "Bip01 R Hand";
    bone.parent = anim::RawBone::kRootParent;
    raw.bones.push_back(bone);
    auto named = acclaim::WithAsfNames(raw);
    ASSERT_TRUE(named);
    EXPECT_EQ(named->bones[0].name, "Bip01_R_Hand");
    bone.name = "Bip01_R_Hand";
    raw.bones.push_back(bone);
    auto clash = acclaim::WithAsfNames(raw);
    ASSERT_FALSE(clash);
    EXPECT_NE(clash.error().message().find("'Bip01_R_Hand' would be written to ASF as "
                                           "'Bip01_R_Hand', the name of bone 'Bip01 R Hand'"),
              std::string::npos)
        << clash.error().message();
}

// The number of times `word` starts a line (after indentation) in `text`.
int CountLines(const std::string& text, const std::string& word) {
    int n = 0;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        const std::size_t first = line.find_first_not_of(" \t");
        if (first != std::string::npos && line.compare(first, word.size(), word) == 0) ++n;
    }
    return n;
}

// The name after `ROOT`, to the end of its line.
std::string RootName(const std::string& text) {
    const std::size_t at = text.find("ROOT ") + 5;
    const std::size_t end = text.find_first_of("\r\n", at);
    return text.substr(at, end - at);
}

TEST(BvhWriter, ABvhWrittenAgainKeepsItsJointsAndRoot) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    for (const char* name : {"bvh/01_01.bvh", "bvh/walk_normal.bvh", "bvh/example.bvh"}) {
        SCOPED_TRACE(name);
        auto original = core::ReadTextFile(dir + "/" + name);
        ASSERT_TRUE(original);
        auto write_again = [](const std::string& text) {
            auto file = ParseBvh(text, "in.bvh", UpAxis::kY);
            EXPECT_TRUE(file) << file.error().ToString();
            auto skeleton = anim::BuildSkeleton(file->skeleton, 1.0);
            auto clip = anim::BuildClip(*skeleton, file->motion, 1.0 / file->frame_time_s);
            std::string out;
            BvhWriter writer(
                *skeleton, clip->num_frames(), 1.0 / clip->fps(),
                [&](std::string_view chunk) { out += chunk; }, file->skeleton.name);
            anim::LocalPose pose(*skeleton);
            for (int f = 0; f < clip->num_frames(); ++f) {
                clip->GetFrame(*skeleton, f, &pose);
                writer.WriteFrame(pose);
            }
            return out;
        };
        const std::string once = write_again(*original);
        EXPECT_EQ(CountLines(once, "JOINT "), CountLines(*original, "JOINT "));
        EXPECT_EQ(CountLines(once, "End Site"), CountLines(*original, "End Site"));
        EXPECT_EQ(RootName(once), RootName(*original));
        // Written again, it is the same file.
        EXPECT_EQ(write_again(once).substr(0, once.find("MOTION")),
                  once.substr(0, once.find("MOTION")));
    }
}

TEST(BvhWriter, TranslatingBonesWritePositionChannels) {
    // A bone with tx ty tz dofs moves its child joint: the child gets six channels.
    const std::string asf =
        ":units\n length 0.0254\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n"
        ":bonedata\n begin\n  name a\n  direction 0 1 0\n  length 1\n  axis 0 0 30 XYZ\n"
        "  dof rx rz tx ty\n end\n begin\n  name b\n  direction 1 0 0\n  length 0.5\n"
        "  axis 10 0 0 ZYX\n  dof rx ry rz l\n end\n begin\n  name c\n  direction 0 0 1\n"
        "  length 0.3\n  axis 0 0 0 XYZ\n  dof ry\n end\n"
        ":hierarchy\n begin\n  root a\n  a b\n  b c\n end\n";
    const std::string amc =
        ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 1 0 0 0 0\na 10 20 0.1 0.2\nb 5 6 7 0.1\nc 40\n"
        "2\nroot 1 1 0 30 -20 10\na -30 45 -0.2 0.3\nb -50 60 70 -0.2\nc -80\n";
    auto raw = acclaim::ParseAsf(asf, "t.asf");
    ASSERT_TRUE(raw) << raw.error().ToString();
    auto skeleton = anim::BuildSkeleton(*raw, raw->DefaultScale());
    ASSERT_TRUE(skeleton) << skeleton.error().ToString();
    auto motion = acclaim::ParseAmc(amc, "t.amc", *raw);
    ASSERT_TRUE(motion) << motion.error().ToString();
    auto clip = anim::BuildClip(*skeleton, *motion, 30.0);
    ASSERT_TRUE(clip) << clip.error().ToString();
    const Loaded in{std::move(*skeleton), std::move(*clip)};
    const std::string text = WriteBvh(in);
    EXPECT_NE(text.find("JOINT b\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t\tCHANNELS 6 Xposition"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("JOINT c\n\t\t\t{\n\t\t\t\tOFFSET 0.5 0 0\n\t\t\t\tCHANNELS 6 Xposition"),
              std::string::npos)
        << text;
    ExpectSameJoints(in, LoadBvhText(text, 1.0), 1e-9);
}

}  // namespace
}  // namespace mocap::bvh
