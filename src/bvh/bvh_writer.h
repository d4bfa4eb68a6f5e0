// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// BVH writer: a skeleton and its poses, frame by frame, as a Biovision Hierarchy that Blender's
// and three.js's readers (and bvh_parser.h) turn back into the same joint positions.
//
//  - One joint per bone, named as the bone, at the bone's start (the root at the root); a bone's
//    rest vector (direction x length) is the OFFSET of each of its children, and an End Site's
//    for a bone with none. The root is `ROOT root` unless named. The connector bones a BVH read
//    in has (`P>C`) are folded back into OFFSETs, so a BVH written again keeps its joints.
//  - Units: metres (the world's), so a reader that assumes metres (Blender at scale 1) gets the
//    right size. Y up, as the world.
//  - Channels: the root has Xposition Yposition Zposition and three rotations; every other joint
//    three rotations, or six when the bone translates or its parent's length changes (its
//    position relative to the parent joint, in the parent's frame, replacing the OFFSET).
//    Rotations hold the joint's rotation relative to its parent, C·M·C⁻¹ for an ASF bone, listed
//    in the bone's order (XYZ, applied x first, is written `Zrotation Yrotation Xrotation`), in
//    degrees, each frame's Euler angles chosen nearest the previous frame's (no 360° jumps).
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "anim/pose.h"
#include "anim/skeleton.h"

namespace mocap::bvh {

class BvhWriter {
  public:
    using Sink = std::function<void(std::string_view chunk)>;

    // Writes the hierarchy and the MOTION header for `num_frames` frames (>= 1) at
    // `frame_time_s` seconds each, the root joint named `root_name`. `skeleton` must outlive
    // the writer.
    BvhWriter(const anim::Skeleton& skeleton, int num_frames, double frame_time_s, Sink sink,
              std::string root_name = "root");

    // Writes one frame line from a local pose of `skeleton`.
    void WriteFrame(const anim::LocalPose& pose);

  private:
    struct JointOut {
        int bone = 0;
        int parent_joint = -1;   // the bone of the BVH parent joint; -1 for the root
        bool positions = false;  // writes Xposition Yposition Zposition first
        std::array<int, 3> listed_axes{2, 1, 0};  // axes of the rotation channels, as listed
        math::Vec3 previous_angles{0, 0, 0};      // radians, by axis
    };
    // A connector bone of a BVH read in (`P>C`, no rotations, see bvh_parser.h): written as
    // OFFSETs (and an End Site where it ends a chain), not as a joint, so that BVH -> BVH keeps
    // the file's joints; one carrying a child's position channels gives that child them back.
    bool IsConnector(int bone) const;
    math::Vec3 RestVector(int bone) const;  // direction x length (metres); zero for the root
    // Joint `bone` at `offset` from its BVH parent joint; `moved`: a bone between them moves
    // the joint (a translation or length dof), so it gets position channels.
    void WriteJoint(int bone, int parent_joint, const math::Vec3& offset, bool moved, int depth,
                    std::string* out);
    // The joints hanging from bone `through` (connectors folded into their OFFSETs).
    void WriteChildren(int through, int parent_joint, const math::Vec3& offset, bool moved,
                       int depth, std::string* out);
    void WriteEndSite(const math::Vec3& offset, int depth, std::string* out) const;

    const anim::Skeleton& skeleton_;
    Sink sink_;
    std::string root_name_;
    std::vector<std::vector<int>> children_;
    std::vector<JointOut> joints_;  // in file (depth-first) order
    anim::WorldPose world_;
    std::string line_;
};

}  // namespace mocap::bvh
