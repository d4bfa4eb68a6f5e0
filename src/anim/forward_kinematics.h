// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Forward kinematics (DESIGN.md §2), one forward loop over the depth-first bones:
//   root:  H_root = C_root * M_root,  p_root = root_position + T
//   bone b with parent p:  H_b = H_p * (C_p^-1 C_b) * M_b,
//          start_b = end_p + (H_p * C_p^-1 C_b) * t_b          (t_b: tx/ty/tz channels, metres)
//          end_b   = start_b + H_b * C_b^-1 * direction_b * (length_b + l_b)
// which equals G_b = G_p * C_b * M_b * C_b^-1 with H_b = G_b * C_b. No allocation; the caller owns
// both poses, which must be sized for `skeleton` (checked).
#pragma once

#include "anim/pose.h"

namespace mocap::anim {

void ForwardKinematics(const Skeleton& skeleton, const LocalPose& local, WorldPose* world);

// The rest pose (all channels zero) in the world.
WorldPose RestPose(const Skeleton& skeleton);

// The rest pose's standing height: its extent along y, lowest to highest joint (metres).
double RestHeight(const Skeleton& skeleton);

}  // namespace mocap::anim
