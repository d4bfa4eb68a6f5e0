// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "bvh/bvh_writer.h"

#include <fmt/format.h>

#include "anim/forward_kinematics.h"
#include "core/check.h"
#include "math/rotation.h"

namespace mocap::bvh {
namespace {

constexpr const char* kRotationNames[] = {"Xrotation", "Yrotation", "Zrotation"};

// True when bone `b` moves its children's starts beyond its rest vector (tx ty tz or l).
bool MovesChildren(const anim::BoneInfo& b) {
    for (const anim::Channel c : b.dofs) {
        if (anim::IsTranslation(c) || c == anim::Channel::kL) return true;
    }
    return false;
}

// G_b = H_b * C_b^-1: the rotation bone b applies to its subtree, in the world.
math::Quat Applied(const anim::Skeleton& skeleton, const anim::WorldPose& world, int b) {
    return world.orientations[b] * skeleton.bone(b).axis.conjugate();
}

}  // namespace

BvhWriter::BvhWriter(const anim::Skeleton& skeleton, int num_frames, double frame_time_s, Sink sink)
    : skeleton_(skeleton), sink_(std::move(sink)), world_(skeleton) {
    CHECK(num_frames >= 1 && frame_time_s > 0);
    children_.resize(static_cast<std::size_t>(skeleton.num_bones()));
    for (int b = 1; b < skeleton.num_bones(); ++b) children_[skeleton.parents()[b]].push_back(b);
    std::string out = "HIERARCHY\n";
    WriteJoint(0, 0, &out);
    out += fmt::format("MOTION\nFrames: {}\nFrame Time: {:.10g}\n", num_frames, frame_time_s);
    sink_(out);
}

void BvhWriter::WriteJoint(int bone, int depth, std::string* out) {
    const std::string indent(static_cast<std::size_t>(depth), '\t');
    const anim::BoneInfo& info = skeleton_.bone(bone);
    const int parent = bone == 0 ? -1 : skeleton_.parents()[bone];
    JointOut joint;
    joint.bone = bone;
    joint.positions = bone == 0 || (parent > 0 && MovesChildren(skeleton_.bone(parent)));
    const std::array<int, 3> applied = math::AxesOf(info.order);
    joint.listed_axes = {applied[2], applied[1], applied[0]};
    joints_.push_back(joint);
    // A child of the root starts at the root; any other joint at its parent bone's end.
    const math::Vec3 offset =
        parent <= 0 ? math::Vec3::Zero()
                    : math::Vec3(skeleton_.bone(parent).direction * skeleton_.bone(parent).length);
    *out += fmt::format("{}{} {}\n{}{{\n", indent, bone == 0 ? "ROOT" : "JOINT", info.name, indent);
    *out += fmt::format("{}\tOFFSET {:.10g} {:.10g} {:.10g}\n", indent, offset.x(), offset.y(),
                        offset.z());
    *out += fmt::format("{}\tCHANNELS {}{}", indent, joint.positions ? 6 : 3,
                        joint.positions ? " Xposition Yposition Zposition" : "");
    for (const int axis : joint.listed_axes) *out += fmt::format(" {}", kRotationNames[axis]);
    *out += "\n";
    for (const int child : children_[bone]) WriteJoint(child, depth + 1, out);
    if (children_[bone].empty()) {
        const math::Vec3 end = info.direction * info.length;
        *out += fmt::format(
            "{0}\tEnd Site\n{0}\t{{\n{0}\t\tOFFSET {1:.10g} {2:.10g} {3:.10g}\n"
            "{0}\t}}\n",
            indent, end.x(), end.y(), end.z());
    }
    *out += fmt::format("{}}}\n", indent);
}

void BvhWriter::WriteFrame(const anim::LocalPose& pose) {
    anim::ForwardKinematics(skeleton_, pose, &world_);
    line_.clear();
    for (JointOut& joint : joints_) {
        const int b = joint.bone;
        const int parent = b == 0 ? -1 : skeleton_.parents()[b];
        if (joint.positions) {
            math::Vec3 at = world_.positions[0];  // the root, in the world
            if (b != 0) {
                // Relative to the parent joint (the parent bone's start), in its frame.
                const int grandparent = parent == 0 ? 0 : skeleton_.parents()[parent];
                const math::Vec3 parent_start = world_.positions[grandparent];
                at = Applied(skeleton_, world_, parent).conjugate() *
                     (world_.positions[parent] - parent_start);
            }
            line_ += fmt::format("{:.10g} {:.10g} {:.10g} ", at.x(), at.y(), at.z());
        }
        const math::Quat local = parent < 0
                                     ? Applied(skeleton_, world_, b)
                                     : math::Quat(Applied(skeleton_, world_, parent).conjugate() *
                                                  Applied(skeleton_, world_, b));
        joint.previous_angles =
            math::QuaternionToEuler(local, skeleton_.bone(b).order, joint.previous_angles);
        for (const int axis : joint.listed_axes) {
            line_ += fmt::format("{:.10g} ", math::RadToDeg(joint.previous_angles[axis]));
        }
    }
    line_.back() = '\n';
    sink_(line_);
}

}  // namespace mocap::bvh
