// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Sampling a Clip at a continuous source time (seconds). Between frames i and i + 1 with weight
// r in [0, 1): translations and length changes lerp (1 - r) * a + r * b; rotations slerp along
// the shortest arc and are renormalised. Euler angles are never interpolated. Times outside
// [0, duration] clamp to the first or last frame. No allocation; `pose` is caller-owned and sized
// for `skeleton`.
#pragma once

#include "anim/clip.h"

namespace mocap::anim {

void SampleClip(const Skeleton& skeleton, const Clip& clip, double source_time_s, LocalPose* pose);

// The number of output frames at `output_fps` that fit in the clip: frames at k / output_fps for
// k = 0, 1, ... while k / output_fps <= duration (with a 1e-9 s tolerance, so an output rate
// equal to the source rate yields exactly one output frame per source frame).
int CountOutputFrames(const Clip& clip, double output_fps);

}  // namespace mocap::anim
