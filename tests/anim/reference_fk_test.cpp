// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Forward kinematics on the real CMU reference clips, checked against an independent computation
// (issue #19). The test reads the ASF and AMC files with its own small parser and runs the
// Acclaim FK with its own 3x3 matrices (plain doubles; Eigen only for the matrix algebra), never
// through src/acclaim or src/anim, then compares every joint of every frame with what the library
// computes (Clip::GetFrame and SampleClip at the frame's time, as `mocap-render joints` samples,
// each followed by ForwardKinematics).
//
// The Acclaim definition used here (column vectors, right-handed, angles as the files give them):
//  - An Euler order names the axes in the order they are applied: "XYZ" with angles (x, y, z) is
//    Rz(z) * Ry(y) * Rx(x). A bone's `axis ax ay az ORDER` gives C, its rest frame in the world.
//  - A bone's motion M is the product of its rotation dofs in the order the `dof` line lists
//    them, the first listed applied first (`dof rx rz` with values (a, b): Rz(b) * Rx(a)). The
//    root's motion uses the rotation channels of its `order` line the same way, and its rest
//    frame C_root comes from `orientation` in the root's `axis` order. (In the CMU files every
//    dof list is in X, Y, Z order and every axis order is XYZ, so reading M in the axis order
//    instead, as the library documents, gives the same rotation.)
//  - World rotations: W_root = C_root * M_root * C_root^-1, and W_b = W_p * C_b * M_b * C_b^-1 for
//    bone b with parent p. `direction` is a unit vector in the world frame of the rest pose, so
//    bone b runs from its parent's end to end_b = end_p + W_b * direction_b * length_b. The
//    direction is normalised first: the files round it to 6 digits (its norm is off 1 by up
//    to 5.6e-7), while `length` carries the bone's length.
//  - The root's joint is at `position` + (TX, TY, TZ) of the frame, both in the world frame.
//  - A bone missing from a frame (lhipjoint/rhipjoint have no dofs; a file cut short may drop
//    the last frame's last bones) has all its dof values zero.
// Units: the library's documented conversion (anim/raw_skeleton.h DefaultScale, used by
// LoadActor when no --scale is given) is metres = file length units * 0.0254 / L with L from
// `:units length L` (one unit is 1/L inch), applied to `position`, `length` and the root's
// translation; angles are degrees (`:DEGREES`, `angle deg`) turned into radians. The library
// changes no axes: the world is the files' frame (Y up for CMU), in metres. The comparison is
// done in metres.
//
// Tolerance: |ours - independent| <= 1e-9 * max(1 m, |independent|) for every joint position
// (Euclidean norm), and every entry of the world rotation matrices W_b within 1e-9.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "anim_test_util.h"
#include "test_support.h"

namespace mocap::anim {
namespace {

// ---------------------------------------------------------------------------------------------
// Independent ASF/AMC reading: lines of whitespace-separated tokens.

using Mat3 = Eigen::Matrix3d;
using Vec3d = Eigen::Vector3d;

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

std::string Lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The text's lines as tokens, with `#` comments cut off and empty lines dropped.
std::vector<std::vector<std::string>> TokenLines(const std::string& text) {
    std::vector<std::vector<std::string>> lines;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const std::size_t hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        std::istringstream words(line);
        std::vector<std::string> tokens;
        std::string word;
        while (words >> word) tokens.push_back(word);
        if (!tokens.empty()) lines.push_back(std::move(tokens));
    }
    return lines;
}

double Number(const std::string& token) {
    std::size_t used = 0;
    const double v = std::stod(token, &used);
    EXPECT_EQ(used, token.size()) << "not a number: " << token;
    return v;
}

Vec3d Three(const std::vector<std::string>& t, std::size_t first) {
    EXPECT_GE(t.size(), first + 3);
    return {Number(t.at(first)), Number(t.at(first + 1)), Number(t.at(first + 2))};
}

struct RefBone {
    std::string name;
    Vec3d direction{0, 0, 0};       // as written (world frame of the rest pose)
    double length = 0;              // file length units
    Vec3d axis{0, 0, 0};            // file angle units, about X, Y, Z
    std::string axis_order;         // "XYZ", ...
    std::vector<std::string> dofs;  // "rx", "ry", "rz" (lower case), in the file's order
    std::vector<int> children;      // indices into RefSkeleton::bones
};

struct RefSkeleton {
    double length_unit = 1;               // `:units length L`
    bool degrees = true;                  // `:units angle`
    std::vector<std::string> root_order;  // "tx" ... "rz", the root's AMC value order
    std::string root_axis_order = "XYZ";
    Vec3d root_position{0, 0, 0};     // file length units
    Vec3d root_orientation{0, 0, 0};  // file angle units, in root_axis_order
    std::vector<RefBone> bones;       // file order
    std::vector<int> root_children;

    int Find(const std::string& name) const {
        for (std::size_t i = 0; i < bones.size(); ++i) {
            if (bones[i].name == name) return static_cast<int>(i);
        }
        return -1;
    }
};

RefSkeleton ReadAsf(const std::string& text) {
    RefSkeleton s;
    std::string section;
    RefBone* bone = nullptr;  // the open begin/end block in :bonedata
    for (const auto& t : TokenLines(text)) {
        const std::string key = Lower(t[0]);
        if (key[0] == ':') {
            section = key;
            continue;
        }
        if (section == ":units") {
            if (key == "length") s.length_unit = Number(t.at(1));
            if (key == "angle") s.degrees = Lower(t.at(1)) == "deg";
        } else if (section == ":root") {
            if (key == "order") {
                for (std::size_t i = 1; i < t.size(); ++i) s.root_order.push_back(Lower(t[i]));
            } else if (key == "axis") {
                s.root_axis_order = t.at(1);
            } else if (key == "position") {
                s.root_position = Three(t, 1);
            } else if (key == "orientation") {
                s.root_orientation = Three(t, 1);
            } else {
                ADD_FAILURE() << "unexpected :root line " << t[0];
            }
        } else if (section == ":bonedata") {
            if (key == "begin") {
                s.bones.emplace_back();
                bone = &s.bones.back();
            } else if (key == "end") {
                bone = nullptr;
            } else if (bone == nullptr) {
                ADD_FAILURE() << "bone data outside begin/end: " << t[0];
            } else if (key == "name") {
                bone->name = t.at(1);
            } else if (key == "direction") {
                bone->direction = Three(t, 1);
            } else if (key == "length") {
                bone->length = Number(t.at(1));
            } else if (key == "axis") {
                bone->axis = Three(t, 1);
                bone->axis_order = t.at(4);
            } else if (key == "dof") {
                for (std::size_t i = 1; i < t.size(); ++i) bone->dofs.push_back(Lower(t[i]));
            } else if (key != "id" && key != "limits" && key[0] != '(' && key != "bodymass" &&
                       key != "cofmass") {
                ADD_FAILURE() << "unexpected bone line " << t[0];
            }
        } else if (section == ":hierarchy" && key != "begin" && key != "end") {
            const int parent = key == "root" ? -1 : s.Find(t[0]);
            EXPECT_TRUE(key == "root" || parent >= 0) << "unknown parent " << t[0];
            for (std::size_t i = 1; i < t.size(); ++i) {
                const int child = s.Find(t[i]);
                EXPECT_GE(child, 0) << "unknown child " << t[i];
                (parent < 0 ? s.root_children : s.bones[parent].children).push_back(child);
            }
        }
    }
    return s;
}

// One AMC frame: values per bone, in the bone's dof order (root: its `order` line), file units.
// Index 0 is the root, i + 1 RefSkeleton bone i; a bone the frame does not list has all zeros.
using RefFrame = std::vector<std::vector<double>>;

struct RefMotion {
    bool degrees = true;
    std::vector<RefFrame> frames;
};

RefMotion ReadAmc(const std::string& text, const RefSkeleton& s) {
    RefMotion m;
    m.degrees = s.degrees;
    RefFrame zeros(s.bones.size() + 1);
    zeros[0].assign(s.root_order.size(), 0.0);
    for (std::size_t i = 0; i < s.bones.size(); ++i) zeros[i + 1].assign(s.bones[i].dofs.size(), 0);
    for (const auto& t : TokenLines(text)) {
        if (t[0][0] == ':') {
            if (Lower(t[0]) == ":degrees") m.degrees = true;
            if (Lower(t[0]) == ":radians") m.degrees = false;
            continue;
        }
        if (t.size() == 1 && std::all_of(t[0].begin(), t[0].end(), [](char c) {
                return std::isdigit(static_cast<unsigned char>(c));
            })) {
            EXPECT_EQ(std::stoi(t[0]), static_cast<int>(m.frames.size()) + 1) << "frame number";
            m.frames.push_back(zeros);
            continue;
        }
        if (m.frames.empty()) {
            ADD_FAILURE() << "bone line before the first frame: " << t[0];
            continue;
        }
        const int index = t[0] == "root" ? 0 : s.Find(t[0]) + 1;
        if (index <= 0 && t[0] != "root") {
            ADD_FAILURE() << "unknown bone " << t[0];
            continue;
        }
        std::vector<double>& values = m.frames.back()[index];
        EXPECT_EQ(t.size() - 1, values.size()) << t[0];
        for (std::size_t i = 0; i + 1 < t.size() && i < values.size(); ++i) {
            values[i] = Number(t[i + 1]);
        }
    }
    return m;
}

// ---------------------------------------------------------------------------------------------
// Independent Acclaim FK, in metres and radians.

// The rotation by `angle` radians about axis 'X', 'Y' or 'Z' (column vectors, right-handed).
Mat3 AxisRotation(char axis, double angle) {
    const double c = std::cos(angle);
    const double s = std::sin(angle);
    Mat3 r;
    switch (std::toupper(static_cast<unsigned char>(axis))) {
        case 'X':
            r << 1, 0, 0, 0, c, -s, 0, s, c;
            break;
        case 'Y':
            r << c, 0, s, 0, 1, 0, -s, 0, c;
            break;
        case 'Z':
            r << c, -s, 0, s, c, 0, 0, 0, 1;
            break;
        default:
            ADD_FAILURE() << "bad axis " << axis;
            r.setIdentity();
    }
    return r;
}

// Angles (radians, indexed X, Y, Z) applied in `order` ("XYZ": X first, so Rz * Ry * Rx).
Mat3 EulerMatrix(const Vec3d& angles, const std::string& order) {
    EXPECT_EQ(order.size(), 3u) << order;
    Mat3 r = Mat3::Identity();
    for (char a : order) {
        const int i = std::toupper(static_cast<unsigned char>(a)) - 'X';
        r = AxisRotation(a, angles[i]) * r;
    }
    return r;
}

// The motion rotation of channels `dofs` with `values` (radians after `to_radians`): the
// rotation channels in the order listed, the first applied first; other channels ignored.
Mat3 DofRotation(const std::vector<std::string>& dofs, const std::vector<double>& values,
                 double to_radians) {
    Mat3 r = Mat3::Identity();
    for (std::size_t i = 0; i < dofs.size(); ++i) {
        if (dofs[i][0] == 'r') r = AxisRotation(dofs[i][1], values[i] * to_radians) * r;
    }
    return r;
}

// World joint positions (metres) and world rotations W of one frame; index 0 is the root, i + 1
// RefSkeleton bone i (the bone's end).
struct RefPose {
    std::vector<Vec3d> positions;
    std::vector<Mat3> rotations;
};

RefPose ReferenceFk(const RefSkeleton& s, const RefFrame& frame, bool degrees) {
    const double metres = 0.0254 / s.length_unit;  // metres per file length unit
    const double radians = degrees ? kDegToRad : 1.0;
    RefPose pose;
    pose.positions.assign(s.bones.size() + 1, Vec3d::Zero());
    pose.rotations.assign(s.bones.size() + 1, Mat3::Identity());

    Vec3d translation = Vec3d::Zero();  // TX TY TZ, file length units
    for (std::size_t i = 0; i < s.root_order.size(); ++i) {
        const std::string& c = s.root_order[i];
        if (c[0] == 't') translation[c[1] - 'x'] = frame[0][i];
    }
    const Mat3 c_root = EulerMatrix(s.root_orientation * radians, s.root_axis_order);
    const Mat3 m_root = DofRotation(s.root_order, frame[0], radians);
    pose.rotations[0] = c_root * m_root * c_root.transpose();
    pose.positions[0] = (s.root_position + translation) * metres;

    // Depth first from the root: (RefSkeleton bone, parent's pose index).
    std::vector<std::pair<int, int>> stack;
    for (int child : s.root_children) stack.push_back({child, 0});
    while (!stack.empty()) {
        const auto [i, parent] = stack.back();
        stack.pop_back();
        const RefBone& b = s.bones[i];
        for (const std::string& d : b.dofs) {
            EXPECT_EQ(d[0], 'r') << b.name << ": only rotation dofs are modelled here";
        }
        const Mat3 c = EulerMatrix(b.axis * radians, b.axis_order);
        const Mat3 m = DofRotation(b.dofs, frame[i + 1], radians);
        const Mat3 w = pose.rotations[parent] * c * m * c.transpose();
        pose.rotations[i + 1] = w;
        pose.positions[i + 1] =
            pose.positions[parent] + w * b.direction.normalized() * (b.length * metres);
        for (int child : b.children) stack.push_back({child, i + 1});
    }
    return pose;
}

// ---------------------------------------------------------------------------------------------

// The largest errors over a clip, where the relative position error is largest, and the joints
// out of tolerance (counted, the first one described, so a failure does not flood the log).
struct Worst {
    double relative = 0;  // |ours - independent| / max(1 m, |independent|)
    double metres = 0;    // largest |ours - independent|
    double rotation = 0;  // largest |entry| of W_ours - W_independent
    int frame = 0;
    std::string bone;
    int failures = 0;
    std::string first_failure;
};

// Compares the library's world pose with the independent one and updates `worst`.
void Compare(const Skeleton& skeleton, const RefSkeleton& ref, const WorldPose& ours,
             const RefPose& independent, int frame, Worst* worst) {
    for (int i = 0; i <= static_cast<int>(ref.bones.size()); ++i) {
        const int b = skeleton.FromFileIndex(i);
        const std::string name = i == 0 ? "root" : ref.bones[i - 1].name;
        ASSERT_EQ(skeleton.bone(b).name, name);
        const Vec3d& want = independent.positions[i];
        const double error = (ours.positions[b] - want).norm();
        const double relative = error / std::max(1.0, want.norm());
        // G_b = H_b * C_b^-1 (anim/pose.h): the bone's world rotation W_b.
        const Mat3 g =
            (ours.orientations[b] * skeleton.bone(b).axis.conjugate()).toRotationMatrix();
        const double rotation = (g - independent.rotations[i]).cwiseAbs().maxCoeff();
        if (!(relative <= 1e-9 && rotation <= 1e-9)) {
            if (worst->failures++ == 0) {
                std::ostringstream what;
                what << "frame " << frame << " (0-based) bone " << name << ": position ("
                     << ours.positions[b].transpose() << ") m vs independent (" << want.transpose()
                     << ") m, relative error " << relative << "; rotation entry error " << rotation;
                worst->first_failure = what.str();
            }
        }
        if (relative > worst->relative) {
            worst->relative = relative;
            worst->frame = frame;
            worst->bone = name;
        }
        worst->metres = std::max(worst->metres, error);
        worst->rotation = std::max(worst->rotation, rotation);
    }
}

// Every joint of every frame (frames compared: all of them, N = 1), through Clip::GetFrame and
// through SampleClip at source time f / fps.
TEST(ReferenceFk, JointPositionsMatchTheAcclaimDefinition) {
    MOCAP_REQUIRE_REFERENCE_DIR(dir);
    const auto start = std::chrono::steady_clock::now();
    for (const auto& [asf, amc] : testing::kReferenceClips) {
        SCOPED_TRACE(amc);
        const std::string asf_path = dir + "/" + asf;
        const std::string amc_path = dir + "/" + amc;
        const RefSkeleton ref = ReadAsf(::mocap::testing::Slurp(asf_path));
        const RefMotion motion = ReadAmc(::mocap::testing::Slurp(amc_path), ref);
        ASSERT_EQ(ref.bones.size(), 30u);
        ASSERT_FALSE(motion.frames.empty());

        // The library, loaded as `mocap-render joints` loads it with default options.
        const testing::Loaded lib = testing::LoadFiles(asf_path, amc_path);
        ASSERT_EQ(lib.skeleton.num_bones(), static_cast<int>(ref.bones.size()) + 1);
        ASSERT_EQ(lib.clip.num_frames(), static_cast<int>(motion.frames.size()));
        EXPECT_DOUBLE_EQ(lib.skeleton.scale(), 0.0254 / ref.length_unit);

        LocalPose local(lib.skeleton);
        WorldPose world(lib.skeleton);
        Worst worst;
        for (int f = 0; f < lib.clip.num_frames(); ++f) {
            const RefPose independent = ReferenceFk(ref, motion.frames[f], motion.degrees);
            lib.clip.GetFrame(lib.skeleton, f, &local);
            ForwardKinematics(lib.skeleton, local, &world);
            Compare(lib.skeleton, ref, world, independent, f, &worst);
            SampleClip(lib.skeleton, lib.clip, f / lib.clip.fps(), &local);
            ForwardKinematics(lib.skeleton, local, &world);
            Compare(lib.skeleton, ref, world, independent, f, &worst);
            if (::testing::Test::HasFatalFailure()) return;
        }
        EXPECT_EQ(worst.failures, 0)
            << "joints out of tolerance; the first: " << worst.first_failure;
        std::printf(
            "[ ReferenceFk ] %-22s %3d frames: worst position error %.3g m, worst "
            "relative %.3g (frame %d, %s); worst rotation entry error %.3g\n",
            amc, lib.clip.num_frames(), worst.metres, worst.relative, worst.frame,
            worst.bone.c_str(), worst.rotation);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ ReferenceFk ] all clips in %.3f s\n", seconds);
}

}  // namespace
}  // namespace mocap::anim
