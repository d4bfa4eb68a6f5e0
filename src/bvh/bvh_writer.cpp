// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "bvh/bvh_writer.h"

#include <fmt/format.h>

#include <cmath>

#include "anim/forward_kinematics.h"
#include "core/check.h"
#include "math/rotation.h"

namespace mocap::bvh {
namespace {

constexpr const char* kRotationNames[] = {"Xrotation", "Yrotation", "Zrotation"};

// Angles smaller than this (degrees) are written as 0: what a zero rotation's Euler angles
// come back as after the quaternion round trip.
constexpr double kZeroDegrees = 1e-9;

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

BvhWriter::BvhWriter(const anim::Skeleton& skeleton, int num_frames, double frame_time_s, Sink sink,
                     std::string root_name)
    : skeleton_(skeleton),
      sink_(std::move(sink)),
      root_name_(std::move(root_name)),
      world_(skeleton) {
    CHECK(num_frames >= 1 && frame_time_s > 0);
    children_.resize(static_cast<std::size_t>(skeleton.num_bones()));
    for (int b = 1; b < skeleton.num_bones(); ++b) children_[skeleton.parents()[b]].push_back(b);
    std::string out = "HIERARCHY\n";
    WriteJoint(0, -1, math::Vec3::Zero(), false, 0, &out);
    out += fmt::format("MOTION\nFrames: {}\nFrame Time: {:.10g}\n", num_frames, frame_time_s);
    sink_(out);
}

bool BvhWriter::IsConnector(int bone) const {
    const anim::BoneInfo& info = skeleton_.bone(bone);
    bool rotates = false;
    for (const anim::Channel c : info.dofs) rotates = rotates || anim::IsRotation(c);
    return bone != 0 && !rotates && info.name.find('>') != std::string::npos;
}

math::Vec3 BvhWriter::RestVector(int bone) const {
    const anim::BoneInfo& info = skeleton_.bone(bone);
    return bone == 0 ? math::Vec3::Zero() : math::Vec3(info.direction * info.length);
}

void BvhWriter::WriteJoint(int bone, int parent_joint, const math::Vec3& offset, bool moved,
                           int depth, std::string* out) {
    const std::string indent(static_cast<std::size_t>(depth), '\t');
    const anim::BoneInfo& info = skeleton_.bone(bone);
    JointOut joint;
    joint.bone = bone;
    joint.parent_joint = parent_joint;
    joint.positions = bone == 0 || moved;
    const std::array<int, 3> applied = math::AxesOf(info.order);
    joint.listed_axes = {applied[2], applied[1], applied[0]};
    joints_.push_back(joint);
    *out += fmt::format("{}{} {}\n{}{{\n", indent, bone == 0 ? "ROOT" : "JOINT",
                        bone == 0 ? root_name_ : info.name, indent);
    *out += fmt::format("{}\tOFFSET {:.10g} {:.10g} {:.10g}\n", indent, offset.x(), offset.y(),
                        offset.z());
    *out += fmt::format("{}\tCHANNELS {}{}", indent, joint.positions ? 6 : 3,
                        joint.positions ? " Xposition Yposition Zposition" : "");
    for (const int axis : joint.listed_axes) *out += fmt::format(" {}", kRotationNames[axis]);
    *out += "\n";
    if (children_[bone].empty()) {
        WriteEndSite(RestVector(bone), depth + 1, out);
    } else {
        // The root's translation moves the root itself, not its children relative to it.
        WriteChildren(bone, bone, RestVector(bone), bone != 0 && MovesChildren(info), depth + 1,
                      out);
    }
    *out += fmt::format("{}}}\n", indent);
}

void BvhWriter::WriteChildren(int through, int parent_joint, const math::Vec3& offset, bool moved,
                              int depth, std::string* out) {
    for (const int child : children_[through]) {
        if (!IsConnector(child)) {
            WriteJoint(child, parent_joint, offset, moved, depth, out);
        } else if (children_[child].empty()) {
            WriteEndSite(offset + RestVector(child), depth, out);
        } else {
            // A connector that translates (its child's position channels) moves its children.
            WriteChildren(child, parent_joint, offset + RestVector(child),
                          moved || MovesChildren(skeleton_.bone(child)), depth, out);
        }
    }
}

void BvhWriter::WriteEndSite(const math::Vec3& offset, int depth, std::string* out) const {
    const std::string indent(static_cast<std::size_t>(depth), '\t');
    *out += fmt::format("{0}End Site\n{0}{{\n{0}\tOFFSET {1:.10g} {2:.10g} {3:.10g}\n{0}}}\n",
                        indent, offset.x(), offset.y(), offset.z());
}

void BvhWriter::WriteFrame(const anim::LocalPose& pose) {
    anim::ForwardKinematics(skeleton_, pose, &world_);
    line_.clear();
    for (JointOut& joint : joints_) {
        const int b = joint.bone;
        const int p = joint.parent_joint;  // connectors between have no rotation: G_p applies
        if (joint.positions) {
            math::Vec3 at = world_.positions[0];  // the root, in the world
            if (b != 0) {
                // Relative to the parent joint (its bone's start), in its frame.
                const math::Vec3 parent_start =
                    world_.positions[p == 0 ? 0 : skeleton_.parents()[p]];
                at = Applied(skeleton_, world_, p).conjugate() *
                     (world_.positions[skeleton_.parents()[b]] - parent_start);
            }
            line_ += fmt::format("{:.10g} {:.10g} {:.10g} ", at.x(), at.y(), at.z());
        }
        const math::Quat local = p < 0 ? Applied(skeleton_, world_, b)
                                       : math::Quat(Applied(skeleton_, world_, p).conjugate() *
                                                    Applied(skeleton_, world_, b));
        joint.previous_angles =
            math::QuaternionToEuler(local, skeleton_.bone(b).order, joint.previous_angles);
        for (const int axis : joint.listed_axes) {
            double degrees = math::RadToDeg(joint.previous_angles[axis]);
            if (std::abs(degrees) < kZeroDegrees) degrees = 0;  // rounding noise of zero
            line_ += fmt::format("{:.10g} ", degrees);
        }
    }
    line_.back() = '\n';
    sink_(line_);
}

}  // namespace mocap::bvh
