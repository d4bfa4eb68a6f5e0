// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Poses: caller-owned buffers sized for one skeleton, filled by Clip::GetFrame / sampling (local)
// and by ForwardKinematics (world). Allocate once, reuse every frame.
#pragma once

#include <vector>

#include "anim/skeleton.h"

namespace mocap::anim {

// A skeleton's pose in its bones' own frames.
struct LocalPose {
    LocalPose() = default;
    explicit LocalPose(const Skeleton& skeleton)
        : rotations(skeleton.num_bones(), math::Quat::Identity()),
          translations(skeleton.num_bones(), math::Vec3::Zero()),
          length_deltas(skeleton.num_bones(), 0.0) {}

    // M_b per bone (unit quaternions), in the bone's axis frame C_b.
    std::vector<math::Quat> rotations;
    // Metres. translations[0] is the root's motion translation T (world frame, added to the
    // skeleton's root position); for other bones the tx/ty/tz channels in the bone's axis frame.
    // Read only for Skeleton::translating_bones(); others stay zero.
    std::vector<math::Vec3> translations;
    // Metres added to a bone's length by its `l` channel; read only for lengthening_bones().
    std::vector<double> length_deltas;
};

// A skeleton's pose in the world (metres).
struct WorldPose {
    WorldPose() = default;
    explicit WorldPose(const Skeleton& skeleton)
        : positions(skeleton.num_bones(), math::Vec3::Zero()),
          orientations(skeleton.num_bones(), math::Quat::Identity()) {}

    // End point of each bone; for the root, its position. A bone starts at its parent's entry.
    std::vector<math::Vec3> positions;
    // H_b = G_b * C_b: the world orientation of each bone's axis frame (G_b = H_b * C_b^-1).
    std::vector<math::Quat> orientations;
};

}  // namespace mocap::anim
