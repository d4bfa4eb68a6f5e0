// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Framing: the camera of every output frame of a render, planned once from the whole stage, so
// that each frame's camera is a pure function of its index (a still, a chunk and the whole video
// agree frame for frame).
//
// The fit rig (the default) keeps the actors large. It samples every actor's placed joints at
// the output frames (all of them, or kMaxSamples evenly spaced), pads each frame's box by
// kPadShare of the tallest actor's rest height (the capsules and the head around the joints),
// and then:
//  - frames them still, on the box of all the frames, when that shows them at least
//    1 / kStillRatio as large as following would (a clip that stays in place);
//  - else follows them (a walk, a run): the target is the frames' box centre on the floor,
//    smoothed by a box filter of +-kSmoothingS output seconds (narrowed near the ends so it
//    stays symmetric, and cut where the centre jumps by over kCutShare of the tallest actor's
//    height in one output frame, as a loop does when it starts a lap again), at the mid height
//    of all the frames' box; the distance is constant, the
//    least that keeps every sampled frame's box inside the view (6% margin) around its target,
//    so no limb leaves the frame and the figure does not pulse in size.
// A standing actor then fills about three quarters of the frame's height. The balls' flights are
// not framed (a throw's ball may leave the view; an orbit or lookat camera shows it whole).
// The follow rig always follows (at rig.distance_m when given); orbit and lookat are fixed
// (EvaluateRig on the first actor's clip box).
#pragma once

#include <vector>

#include "scene/camera.h"
#include "scene/stage.h"

namespace mocap::scene {

class Framing {
  public:
    static constexpr int kMaxSamples = 4096;
    static constexpr double kPadShare = 0.07;
    // What is framed fills at most 1 / (1 + kMargin) of the image's half-width and half-height.
    static constexpr double kMargin = 0.25;
    static constexpr double kStillRatio = 1.2;
    static constexpr double kSmoothingS = 1.0;
    static constexpr double kCutSpeed = 15.0;  // body heights per second

    // Plans the cameras of `stage`'s output frames for an image of `aspect` (width / height).
    // Poses the stage (its scratch poses) at every sampled frame. `stage` must outlive the plan.
    static Framing Plan(Stage& stage, const CameraRig& rig, double aspect);

    // The camera of output frame k (clamped to the stage's frames).
    Camera At(int k) const;

    bool following() const { return following_; }
    // The box of every sampled frame's padded joints: what a still fit camera frames.
    const Bounds& box() const { return box_; }

  private:
    Framing() = default;

    CameraRig rig_;
    const Stage* stage_ = nullptr;
    bool by_source_ = false;  // samples the lone actor's source frames, not output frames
    double rate_ = 30;        // samples per second of that clock, before the step
    RigView view_{};
    Camera still_;  // the camera when not following
    bool following_ = false;
    int step_ = 1;                    // frames of that clock between samples
    std::vector<math::Vec3> track_;   // per sample: the followed path (smoothed)
    math::Vec3 eye_offset_{0, 0, 0};  // following: the eye, relative to the path
    double depth_ = 0;                // following: metres from the eye to the target
    Bounds box_;
};

}  // namespace mocap::scene
