// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Clip: an immutable motion for one Skeleton, built once from a RawMotion by BuildClip(). Frame
// f of the clip is at source time f / fps seconds; the clip lasts (num_frames - 1) / fps seconds.
// Rotations are unit quaternions M_b converted from the file's Euler angles once, in each bone's
// rotation order; Euler angles are never kept. Translations and length changes are stored only
// for the skeleton's translating and lengthening bones (metres). Bones are in Skeleton order.
#pragma once

#include <span>
#include <vector>

#include "anim/pose.h"
#include "anim/raw_motion.h"

namespace mocap::anim {

// CMU's capture rate; the AMC format does not store one.
inline constexpr double kDefaultSourceFps = 120.0;

class Clip {
  public:
    int num_frames() const { return num_frames_; }
    int num_bones() const { return num_bones_; }
    double fps() const { return fps_; }  // source frames per second
    double duration() const { return num_frames_ > 1 ? (num_frames_ - 1) / fps_ : 0.0; }  // s

    // Frame f's rotations, one per bone.
    std::span<const math::Quat> rotations(int f) const {
        return {rotations_.data() + static_cast<std::size_t>(f) * num_bones_,
                static_cast<std::size_t>(num_bones_)};
    }
    // Frame f's translations, one per Skeleton::translating_bones() entry (root first), metres.
    std::span<const math::Vec3> translations(int f) const {
        return {translations_.data() + static_cast<std::size_t>(f) * num_translating_,
                static_cast<std::size_t>(num_translating_)};
    }
    // Frame f's length changes, one per Skeleton::lengthening_bones() entry, metres.
    std::span<const double> length_deltas(int f) const {
        return {length_deltas_.data() + static_cast<std::size_t>(f) * num_lengthening_,
                static_cast<std::size_t>(num_lengthening_)};
    }

    // Copies frame f (0 <= f < num_frames) into `pose`, which is sized for the clip's skeleton.
    void GetFrame(const Skeleton& skeleton, int f, LocalPose* pose) const;

  private:
    friend core::Expected<Clip> BuildClip(const Skeleton& skeleton, const RawMotion& motion,
                                          double fps);
    Clip() = default;

    int num_frames_ = 0;
    int num_bones_ = 0;
    int num_translating_ = 0;
    int num_lengthening_ = 0;
    double fps_ = kDefaultSourceFps;
    std::vector<math::Quat> rotations_;     // num_frames x num_bones
    std::vector<math::Vec3> translations_;  // num_frames x num_translating
    std::vector<double> length_deltas_;     // num_frames x num_lengthening
};

// Converts `motion` (laid out for the RawSkeleton `skeleton` was built from) into a Clip at `fps`
// source frames per second. Fails if fps is not finite and > 0, the motion has no frames, or its
// layout does not match the skeleton; and (kInput, at the value) when its largest translation or
// length value (RawMotion::largest_length) is over kMaxBoneLengthM once scaled by the skeleton's
// scale, so every position FK sums stays finite.
core::Expected<Clip> BuildClip(const Skeleton& skeleton, const RawMotion& motion,
                               double fps = kDefaultSourceFps);

}  // namespace mocap::anim
