// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// BVH writer: a skeleton and its poses, frame by frame, as a Biovision Hierarchy that Blender's
// and three.js's readers (and bvh_parser.h) turn back into the same joint positions.
//
//  - One joint per bone, named as the bone, at the bone's start (the root at the root); a bone's
//    rest vector (direction x length) is the OFFSET of each of its children, and an End Site's
//    for a bone with none. The root is `ROOT root`.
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
    // `frame_time_s` seconds each. `skeleton` must outlive the writer.
    BvhWriter(const anim::Skeleton& skeleton, int num_frames, double frame_time_s, Sink sink);

    // Writes one frame line from a local pose of `skeleton`.
    void WriteFrame(const anim::LocalPose& pose);

  private:
    struct JointOut {
        int bone = 0;
        bool positions = false;                   // writes Xposition Yposition Zposition first
        std::array<int, 3> listed_axes{2, 1, 0};  // axes of the rotation channels, as listed
        math::Vec3 previous_angles{0, 0, 0};      // radians, by axis
    };
    void WriteJoint(int bone, int depth, std::string* out);

    const anim::Skeleton& skeleton_;
    Sink sink_;
    std::vector<std::vector<int>> children_;
    std::vector<JointOut> joints_;  // in file (depth-first) order
    anim::WorldPose world_;
    std::string line_;
};

}  // namespace mocap::bvh
