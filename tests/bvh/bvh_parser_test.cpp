// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The BVH reader against an independent evaluation of the same file: a small reader here walks
// the hierarchy and composes 4x4 transforms joint by joint (world = parent * T(offset, or the
// position channels) * R(channels, in listed order)), the textbook reading of BVH. The reader
// under test instead maps joints to bones (with connectors) and runs the project's FK; every
// joint must land in the same place.
#include "bvh/bvh_parser.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "anim/body_parts.h"
#include "anim/clip.h"
#include "anim/forward_kinematics.h"
#include "anim/skeleton.h"
#include "core/file_io.h"
#include "test_support.h"

namespace mocap::bvh {
namespace {

using Affine = Eigen::Affine3d;

// The textbook evaluator: joint name -> world position (file units, file axes), per frame.
class TextbookBvh {
  public:
    explicit TextbookBvh(const std::string& text) : in_(text) {
        std::string word;
        in_ >> word;  // HIERARCHY
        in_ >> word;  // ROOT
        ReadJoint(-1);
        in_ >> word;  // MOTION
        in_ >> word >> frames_;
        in_ >> word >> word >> frame_time_;
        for (double v; in_ >> v;) values_.push_back(v);
    }
    int frames() const { return frames_; }
    double frame_time() const { return frame_time_; }
    int joints() const {
        int n = 0;
        for (const Node& node : nodes_) n += node.end_site ? 0 : 1;
        return n;
    }
    int end_sites() const { return static_cast<int>(nodes_.size()) - joints(); }

    std::map<std::string, Eigen::Vector3d> Positions(int frame) const {
        std::map<std::string, Eigen::Vector3d> out;
        std::vector<Affine> world(nodes_.size());
        std::size_t column = static_cast<std::size_t>(frame) * channels_;
        for (std::size_t j = 0; j < nodes_.size(); ++j) {
            const Node& n = nodes_[j];
            Eigen::Vector3d position = n.offset;
            Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
            for (const std::string& c : n.channels) {
                const double v = values_[column++];
                const int axis = c[0] - 'X';
                if (c.find("position") != std::string::npos) {
                    position[axis] = v;
                } else {
                    rotation =
                        rotation * Eigen::AngleAxisd(v * M_PI / 180, Eigen::Vector3d::Unit(axis))
                                       .toRotationMatrix();
                }
            }
            Affine local = Affine::Identity();
            local.translate(position).rotate(rotation);
            world[j] = n.parent < 0 ? local : world[n.parent] * local;
            if (!n.end_site) out[n.name] = world[j].translation();
        }
        return out;
    }

  private:
    struct Node {
        std::string name;
        bool end_site = false;
        int parent = -1;
        Eigen::Vector3d offset;
        std::vector<std::string> channels;
    };
    void ReadJoint(int parent, bool end_site = false) {
        Node node;
        node.parent = parent;
        node.end_site = end_site;
        std::string word;
        in_ >> node.name >> word;  // name (or Site), {
        in_ >> word >> node.offset.x() >> node.offset.y() >> node.offset.z();
        const int index = static_cast<int>(nodes_.size());
        nodes_.push_back(node);
        for (in_ >> word; word != "}"; in_ >> word) {
            if (word == "CHANNELS") {
                int n = 0;
                in_ >> n;
                for (int i = 0; i < n; ++i) {
                    in_ >> word;
                    nodes_[index].channels.push_back(word);
                }
                channels_ += n;
            } else {
                ReadJoint(index, word == "End");
            }
        }
    }
    std::istringstream in_;
    std::vector<Node> nodes_;
    std::vector<double> values_;
    int frames_ = 0;
    double frame_time_ = 0;
    std::size_t channels_ = 0;
};

struct Built {
    BvhClip file;
    anim::Skeleton skeleton;
    anim::Clip clip;
};

Built Build(BvhClip file, double scale = 1.0) {
    auto skeleton = anim::BuildSkeleton(file.skeleton, scale);
    EXPECT_TRUE(skeleton) << skeleton.error().ToString();
    auto clip = anim::BuildClip(*skeleton, file.motion, 1.0 / file.frame_time_s);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return {std::move(file), std::move(*skeleton), std::move(*clip)};
}

BvhClip MustParse(const std::string& text, UpAxis up = UpAxis::kAuto) {
    auto clip = ParseBvh(text, "test.bvh", up);
    EXPECT_TRUE(clip) << clip.error().ToString();
    return clip ? std::move(*clip) : BvhClip{};
}

// Where joint `name` is in our FK: the start of its bone (the end of the bone it hangs from),
// or the root's position for the root.
Eigen::Vector3d OurJoint(const Built& b, const anim::WorldPose& pose, const std::string& name,
                         bool is_root) {
    if (is_root) return pose.positions[0];
    const int bone = b.skeleton.Find(name);
    EXPECT_GE(bone, 0) << name;
    return bone < 0 ? Eigen::Vector3d::Zero() : pose.positions[b.skeleton.parents()[bone]];
}

// Every joint of `frames` in our FK equals the textbook position (turned to Y up when the file
// was Z up, in metres), to `tolerance` metres.
void ExpectSameJoints(const std::string& text, const Built& b, const std::string& root_name,
                      std::initializer_list<int> frames, double tolerance) {
    const TextbookBvh textbook(text);
    anim::LocalPose local(b.skeleton);
    anim::WorldPose world(b.skeleton);
    for (const int f : frames) {
        b.clip.GetFrame(b.skeleton, f, &local);
        anim::ForwardKinematics(b.skeleton, local, &world);
        for (const auto& [name, file_position] : textbook.Positions(f)) {
            Eigen::Vector3d expected = file_position * b.skeleton.scale();
            if (b.file.z_up) expected = Eigen::Vector3d(expected.x(), expected.z(), -expected.y());
            const Eigen::Vector3d ours = OurJoint(b, world, name, name == root_name);
            EXPECT_LT((ours - expected).norm(), tolerance)
                << name << " frame " << f << ": ours " << ours.transpose() << ", textbook "
                << expected.transpose();
        }
    }
}

// A small figure: a 6-channel root with an OFFSET, a joint with three children (two with
// OFFSETs, one without), a 6-channel non-root joint, a 2-channel joint, End Sites.
const char* const kFigure =
    "HIERARCHY\n"
    "ROOT Hips\n{\n  OFFSET 1 2 3\n  CHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Xrotation Yrotation\n"
    "  JOINT Chest\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 Yrotation Xrotation Zrotation\n"
    "    JOINT mixamorig:LeftArm\n    {\n      OFFSET 5 2 0\n      CHANNELS 2 Zrotation "
    "Xrotation\n      End Site\n      {\n        OFFSET 6 0 0\n      }\n    }\n"
    "    JOINT RightArm\n    {\n      OFFSET -5 2 1\n      CHANNELS 6 Xrotation Yrotation "
    "Zrotation Xposition Yposition Zposition\n      End Site\n      {\n        OFFSET -6 0 0\n"
    "      }\n    }\n"
    "    JOINT Neck\n    {\n      OFFSET 0 0 0\n      CHANNELS 3 Xrotation Yrotation Zrotation\n"
    "      End Site\n      {\n        OFFSET 0 4 0\n      }\n    }\n"
    "  }\n"
    "  JOINT LeftLeg\n  {\n    OFFSET 2 0 0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n"
    "    End Site\n    {\n      OFFSET 0 -9 0\n    }\n  }\n"
    "}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.04\n"
    "1 2 3 0 0 0 0 0 0 0 0 0 0 0 -5 2 1 0 0 0 0 0 0\n"
    "1.5 2.5 -3 30 -20 45 10 20 30 40 -50 15 25 35 -4 3 2 5 -10 15 -20 25 -30\n"
    "-2 1 0 -90 45 10 -30 60 -15 80 10 170 -60 20 -6 1 0.5 -45 90 -30 12 -34 56\n";

TEST(BvhParser, JointsLandWhereTheTextbookReadingPutsThem) {
    const Built b = Build(MustParse(kFigure));
    EXPECT_EQ(b.file.num_joints, 6);
    EXPECT_EQ(b.file.num_end_sites, 4);
    EXPECT_EQ(b.file.motion.num_frames, 3);
    EXPECT_DOUBLE_EQ(b.file.frame_time_s, 0.04);
    ExpectSameJoints(kFigure, b, "Hips", {0, 1, 2}, 1e-12);
}

TEST(BvhParser, ListedRotationsComposeLeftToRight) {
    // Xrotation 90 then Yrotation 90, listed in that order: R = Rx(90) * Ry(90), so the child's
    // (1, 0, 0) goes to (0, 0, -1) by Ry, then to (0, 1, 0) by Rx.
    const std::string text =
        "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation Yrotation\nJOINT b\n{\n"
        "OFFSET 1 0 0\nEnd Site\n{\nOFFSET 1 0 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n"
        "90 90\n";
    const Built b = Build(MustParse(text, UpAxis::kY));
    anim::LocalPose local(b.skeleton);
    anim::WorldPose world(b.skeleton);
    b.clip.GetFrame(b.skeleton, 0, &local);
    anim::ForwardKinematics(b.skeleton, local, &world);
    const Eigen::Vector3d at = OurJoint(b, world, "b", false);
    EXPECT_LT((at - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12) << at.transpose();
}

TEST(BvhParser, LayoutFreedomsReadAlike) {
    // CRLF, tabs, braces on the keyword's line, lower-case keywords, a numbered End Site, a
    // missing leading zero and exponents: the same figure as kFigure.
    std::string text = kFigure;
    auto replace_all = [&](const std::string& from, const std::string& to) {
        for (std::size_t at = text.find(from); at != std::string::npos;
             at = text.find(from, at + to.size())) {
            text.replace(at, from.size(), to);
        }
    };
    replace_all("\n", "\r\n");
    replace_all("  ", "\t");
    replace_all("\r\n{", " {");
    replace_all("End Site", "End Site7");
    replace_all("OFFSET", "offset");
    replace_all("Frame Time: 0.04", "Frame Time:\t.04");
    replace_all("1.5 2.5", "15e-1 2.5e0");
    const Built plain = Build(MustParse(kFigure));
    const Built varied = Build(MustParse(text));
    EXPECT_EQ(plain.file.motion.values, varied.file.motion.values);
    EXPECT_EQ(plain.skeleton.num_bones(), varied.skeleton.num_bones());
}

TEST(BvhParser, ZUpFilesAreTurnedToStandOnY) {
    // A 1.7-unit figure along +Z: read as Z up, the head ends up above the hips along Y.
    const std::string text =
        "HIERARCHY\nROOT hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
        "Zrotation Xrotation Yrotation\nJOINT spine\n{\nOFFSET 0 0 0.3\nCHANNELS 3 Zrotation "
        "Xrotation Yrotation\nJOINT head\n{\nOFFSET 0 0.05 0.4\nCHANNELS 3 Zrotation "
        "Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 0 0.2\n}\n}\n}\nJOINT leg\n{\nOFFSET 0.1 0 0\n"
        "CHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 0 -0.8\n}\n}\n}\n"
        "MOTION\nFrames: 2\nFrame Time: 0.5\n0 0 0.8 0 0 0 0 0 0 0 0 0 0 0 0\n"
        "0.1 0.2 0.9 30 10 -20 5 15 -25 40 -10 20 -35 45 5\n";
    const Built b = Build(MustParse(text));
    EXPECT_TRUE(b.file.z_up);
    EXPECT_TRUE(b.file.up_guessed);
    EXPECT_EQ(b.file.unit_name, "m");
    ExpectSameJoints(text, b, "hips", {0, 1}, 1e-12);
    const anim::WorldPose rest = anim::RestPose(b.skeleton);
    EXPECT_GT(rest.positions[b.skeleton.Find("head")].y(), 0.5);
    // Said to be Y up, it lies along Z.
    const BvhClip as_y = MustParse(text, UpAxis::kY);
    EXPECT_FALSE(as_y.z_up);
    EXPECT_FALSE(as_y.up_guessed);
}

TEST(BvhParser, TheUnitIsGuessedFromTheRestHeight) {
    auto with_height = [](double h) {
        return "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 3 Xrotation Yrotation Zrotation\n"
               "JOINT up\n{\nOFFSET 0 " +
               std::to_string(h / 2) +
               " 0\nEnd Site\n{\nOFFSET 0 0.0 0\n}\n}\nJOINT down\n{\n"
               "OFFSET 0 " +
               std::to_string(-h / 2) +
               " 0\nEnd Site\n{\nOFFSET 0 0 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n0 0 0\n";
    };
    const struct {
        double height;
        const char* unit;
        double metres_per_unit;
    } cases[] = {{1.8, "m", 1},
                 {175, "cm", 0.01},
                 {1650, "mm", 0.001},
                 {68, "inch", 0.0254},
                 {31, "CMU unit (1/0.45 inch)", 0.0254 / 0.45}};
    for (const auto& c : cases) {
        const BvhClip clip = MustParse(with_height(c.height));
        EXPECT_EQ(clip.unit_name, c.unit) << c.height;
        EXPECT_NEAR(clip.skeleton.DefaultScale(), c.metres_per_unit, 1e-15) << c.height;
        EXPECT_NEAR(clip.rest_height, c.height, 1e-9);
    }
}

TEST(BvhParser, ErrorsNameTheFileLineAndColumn) {
    const struct {
        std::string text;
        std::string message;
    } cases[] = {
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0\n}\n", "test.bvh:5:1: expected a number for OFFSET"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Wrotation\n}\n",
         "test.bvh:5:12: unexpected 'Wrotation' (expected a channel"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT b\n{\nOFFSET 1 0 0\n}"
         "\n}\nMOTION\nFrames: 2\nFrame Time: 0.1\n1\n2 3\n",
         "test.bvh:15:3: frame 2 has more than 1 values"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT b\n{\nOFFSET 1 0 0\n}"
         "\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n1",
         "test.bvh:14:2: the last line has no line break"},
        {"HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\nJOINT a\n{\nOFFSET 1 0 0\n}"
         "\n}\n",
         "test.bvh:6:7: joint 'a' is declared twice"},
    };
    for (const auto& c : cases) {
        auto clip = ParseBvh(c.text, "test.bvh");
        ASSERT_FALSE(clip) << c.text;
        EXPECT_EQ(clip.error().ToString().rfind(c.message, 0), 0u)
            << clip.error().ToString() << "\n  expected to start with: " << c.message;
    }
}

TEST(BvhParser, ABomAndAGluedFrameCountAreRead) {
    std::string text = kFigure;
    text.replace(text.find("Frames: 3"), 9, "Frames:3");
    const Built plain = Build(MustParse(kFigure));
    const Built varied = Build(MustParse("\xEF\xBB\xBF" + text));
    EXPECT_EQ(plain.file.motion.values, varied.file.motion.values);
}

TEST(BvhParser, NamesWithSpacesAndZUpByTheHeadAndFeet) {
    // A Z-up T-pose whose arms span its height along Y: the extents cannot tell, the names can.
    const std::string text =
        "HIERARCHY\nROOT Bip01 Pelvis\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Xrotation "
        "Yrotation\nJOINT Bip01 Head {\nOFFSET 0 0 0.7\nEnd Site\n{\nOFFSET 0 0 0.2\n}\n}\n"
        "JOINT Bip01 L Hand\n{\nOFFSET 0 0.85 0.5\nEnd Site\n{\nOFFSET 0 0.1 0\n}\n}\n"
        "JOINT Bip01 R Hand\n{\nOFFSET 0 -0.85 0.5\nEnd Site\n{\nOFFSET 0 -0.1 0\n}\n}\n"
        "JOINT Bip01 L Foot\n{\nOFFSET 0 0.1 -0.9\nEnd Site\n{\nOFFSET 0.1 0 0\n}\n}\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n";
    const Built b = Build(MustParse(text));
    EXPECT_TRUE(b.file.z_up);
    EXPECT_EQ(b.file.skeleton.name, "Bip01 Pelvis");
    EXPECT_GE(b.skeleton.Find("Bip01 R Hand"), 0);
    EXPECT_EQ(b.skeleton.bone(anim::FindBodyPart(b.skeleton, anim::BodyPart::kRightHand)).name,
              "Bip01 R Hand");
    const anim::WorldPose rest = anim::RestPose(b.skeleton);
    EXPECT_GT(rest.positions[b.skeleton.Find("Bip01 Head")].y(), 0.8);  // its End Site
}

TEST(BvhParser, JointsWithoutChannelsCannotClaimMoreBoneFramesThanTheFileHolds) {
    // 300 channel-less joints and 4000 one-value frames: 1.2 M bone-frames from a file of
    // about 15 KB, whose clip would take 40 MB; refused before any frame is stored.
    std::string text = "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
    for (int i = 0; i < 300; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
    text += "End Site\n{\nOFFSET 0 1 0\n}\n";
    for (int i = 0; i <= 300; ++i) text += "}\n";
    text += "MOTION\nFrames: 4000\nFrame Time: 0.01\n";
    for (int i = 0; i < 4000; ++i) text += "0\n";
    auto clip = ParseBvh(text, "wide.bvh");
    ASSERT_FALSE(clip);
    EXPECT_NE(clip.error().ToString().find("more than this"), std::string::npos)
        << clip.error().ToString();
}

TEST(BvhParser, DeepNestingIsRefusedNotRecursedInto) {
    std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\n";
    for (int i = 1; i <= 5000; ++i) text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\n";
    auto clip = ParseBvh(text, "deep.bvh");
    ASSERT_FALSE(clip);
    EXPECT_NE(clip.error().ToString().find("more than 1024 joints"), std::string::npos)
        << clip.error().ToString();
}

TEST(BodyParts, HandsFeetAndHeadAreFoundAcrossNamingSchemes) {
    using anim::BodyPart;
    EXPECT_EQ(anim::NormalizedBoneName("mixamorig:Right_Hand"), "righthand");
    EXPECT_EQ(anim::NormalizedBoneName("Hand.R"), "handr");
    const struct {
        std::vector<std::string> names;
        BodyPart part;
        std::string expected;
    } cases[] = {
        {{"rhumerus", "rradius", "rwrist", "rhand", "rfingers"}, BodyPart::kRightHand, "rfingers"},
        {{"RightForeArm", "RightWristJoint", "RightFingersJoint"},
         BodyPart::kRightHand,
         "RightFingersJoint"},
        {{"mixamorig:RightForeArm", "mixamorig:RightHand"},
         BodyPart::kRightHand,
         "mixamorig:RightHand"},
        {{"forearm_r", "hand_r"}, BodyPart::kRightHand, "hand_r"},
        {{"LeftArm", "LeftHand", "LeftFingerBase"}, BodyPart::kLeftHand, "LeftFingerBase"},
        {{"LeftKnee", "LeftAnkle"}, BodyPart::kLeftFoot, "LeftAnkle"},
        {{"RightFoot", "RightToeBase"}, BodyPart::kRightFoot, "RightToeBase"},
        {{"Neck", "HEAD"}, BodyPart::kHead, "HEAD"},
        {{"Neck", "Spine"}, BodyPart::kHead, ""},
    };
    for (const auto& c : cases) {
        std::string text = "HIERARCHY\nROOT base\n{\nOFFSET 0 0 0\n";
        for (const std::string& n : c.names) text += "JOINT " + n + "\n{\nOFFSET 0 1 0\n";
        text += "End Site\n{\nOFFSET 0 1 0\n}\n";
        for (std::size_t i = 0; i <= c.names.size(); ++i) text += "}\n";
        text += "MOTION\nFrames: 1\nFrame Time: 1\n\n";
        const Built b = Build(MustParse(text));
        const int found = anim::FindBodyPart(b.skeleton, c.part);
        EXPECT_EQ(found < 0 ? "" : b.skeleton.bone(found).name, c.expected) << c.names.front();
    }
}

TEST(BvhReference, EachSharedFileReadsAndMatchesTheTextbook) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const struct {
        const char* file;
        int joints, end_sites, frames;
        double frame_time;
        bool z_up;
        const char* unit;
        const char* root;
    } files[] = {
        {"bvh/01_01.bvh", 31, 7, 2752, 0.0083333, false, "CMU unit (1/0.45 inch)", "Hips"},
        {"bvh/walk_normal.bvh", 21, 5, 208, 0.033368, true, "m", "pelvis"},
        {"bvh/example.bvh", 18, 5, 375, 0.0333333, false, "cm", "Hips"},
    };
    for (const auto& f : files) {
        SCOPED_TRACE(f.file);
        const std::string path = dir + "/" + f.file;
        auto text = core::ReadTextFile(path);
        ASSERT_TRUE(text) << text.error().ToString();
        auto read = ReadBvhFile(path);
        ASSERT_TRUE(read) << read.error().ToString();
        const TextbookBvh textbook(*text);
        EXPECT_EQ(read->num_joints, f.joints);
        EXPECT_EQ(textbook.joints(), f.joints);
        EXPECT_EQ(read->num_end_sites, f.end_sites);
        EXPECT_EQ(textbook.end_sites(), f.end_sites);
        EXPECT_EQ(read->motion.num_frames, f.frames);
        EXPECT_EQ(textbook.frames(), f.frames);
        EXPECT_DOUBLE_EQ(read->frame_time_s, f.frame_time);
        EXPECT_EQ(read->z_up, f.z_up);
        EXPECT_EQ(read->unit_name, f.unit);
        const double scale = read->skeleton.DefaultScale();
        const Built b = Build(std::move(*read), scale);
        const int last = f.frames - 1;
        ExpectSameJoints(*text, b, f.root, {0, 1, last / 2, last}, 1e-9);
    }
}

}  // namespace
}  // namespace mocap::bvh
