// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Sampling a Clip at a continuous source time (seconds). Between frames i and i + 1 with weight
// r in [0, 1): translations and length changes lerp (1 - r) * a + r * b; rotations slerp along
// the shortest arc and are renormalised. Euler angles are never interpolated. Times outside
// [0, duration] clamp to the first or last frame, and a time within 1e-9 frames of a frame time
// returns that frame exactly. No allocation; `pose` is caller-owned and sized for `skeleton`.
//
// A bone can only turn about the axes it has dofs for. For one or three rotation dofs slerp stays
// in that set; for two (e.g. CMU's `rx rz` feet) the slerp of two such rotations can gain a small
// turn about the third axis (second order in the frame-to-frame change), so the result is
// projected back onto the nearest rotation about the bone's two axes (math::NearestTwoAxisAngles).
// A sampled pose is therefore always one an AMC file can hold, and exporting it loses nothing.
#pragma once

#include "anim/clip.h"

namespace mocap::anim {

void SampleClip(const Skeleton& skeleton, const Clip& clip, double source_time_s, LocalPose* pose);

// Where source time `source_time_s` falls: between `frame` and `frame + 1` at `weight` in [0, 1),
// clamped to the clip, snapped to a frame within 1e-9 frames (as SampleClip samples).
struct ClipPosition {
    int frame = 0;
    double weight = 0.0;
};
ClipPosition PositionInClip(const Clip& clip, double source_time_s);

// The root's motion translation T (metres) at a source time, as SampleClip would give it, without
// sampling the rest of the pose.
math::Vec3 SampleRootTranslation(const Clip& clip, double source_time_s);

// Drops the part of `q` that turns about axes outside `axes_mask` (see Skeleton::rotation_axes),
// in rotation order `order`. Identity for an empty mask; `q` itself for a full one.
math::Quat ProjectToRotationAxes(const math::Quat& q, std::uint8_t axes_mask,
                                 math::RotationOrder order);

}  // namespace mocap::anim
