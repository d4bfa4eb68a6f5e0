// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Converting sampled poses back to file channel values (the inverse of BuildClip), for writing
// a warped motion: each bone's rotation becomes Euler angles in the bone's own order, only its
// dofs are kept, angles in the file's unit and translations in file length units. At each frame
// the solution nearest the previous frame's angles is chosen, so a motion never jumps by 360
// degrees or flips between the two Euler families except through gimbal lock.
#pragma once

#include <span>

#include "anim/pose.h"
#include "anim/raw_motion.h"

namespace mocap::anim {

class EulerExporter {
  public:
    // `layout` is the channel layout of the motion being rewritten (RawMotion::layout);
    // `degrees` the angle unit to write. The skeleton must outlive the exporter.
    EulerExporter(const Skeleton& skeleton, ChannelLayout layout, bool degrees);

    // Converts the next frame from `pose` into `row` (layout.channels_per_frame values).
    // `reference`, when given, is a row of file values (e.g. the nearest frame of the input)
    // whose angles the first frame's solution is chosen near; without one it is the principal
    // solution (math::QuaternionToEulerPrincipal). Later frames follow the previous frame.
    void Convert(const LocalPose& pose, std::span<const double> reference, std::span<double> row);

    // Converts the next frame (as Convert) and appends it to the motion Take returns.
    void Append(const LocalPose& pose, std::span<const double> reference = {});

    // The motion so far; first_frame_number as given.
    RawMotion Take(int first_frame_number = 1);

  private:
    const Skeleton& skeleton_;
    RawMotion motion_;
    std::vector<math::Vec3> previous_angles_;  // per bone, radians, by axis
    bool has_previous_ = false;
};

}  // namespace mocap::anim
