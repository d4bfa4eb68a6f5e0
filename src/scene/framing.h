// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Framing: the camera of every output frame of a render, planned once from the whole stage, so
// that each frame's camera is a pure function of its index (a still, a chunk and the whole video
// agree frame for frame).
//
// The fit rig (the default) keeps the actors large. It samples every joint at every frame of a
// clock (a lone actor's source frames, so that a warp changes when a pose is shown, not how it is
// framed; with several actors, the output frames; at most kMaxSamples, evenly spaced), each joint
// a sphere of kPadShare of the tallest actor's rest height (the capsules and the head around it),
// and looks along the rig's direction (ViewOf: a long path is seen from its side):
//  - still, when that shows the actors at least 1 / kStillRatio as large as following would (a
//    clip that stays in place): the closest eye that holds every sphere of every frame inside
//    1 / (1 + kMargin) of the image, centred (ViewFit, a closed form);
//  - else following (a walk, a run): the frames' box centre on the floor, smoothed by a
//    least-squares line over +-kSmoothingS seconds of that clock (exact for a steady walk, ends
//    included) and cut where it jumps faster than kCutSpeed body heights a second (a loop
//    starting its lap again), plus one constant eye offset fitted the same way around it, so
//    no limb leaves the frame and the figure does not pulse in size.
// A standing actor then fills about 60-70% of the frame's height. The balls' flights are not
// framed (a throw's ball may leave the view; an orbit or lookat camera shows it whole).
// The follow rig always follows (at rig.distance_m when given, looking at the path); orbit and
// lookat are fixed (EvaluateRig on the first actor's clip box).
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
    // Frame k's camera into `scene`; when following, its floor square too, centred under the
    // camera's target: a followed walk may go beyond any one square (120 m across), and the
    // checker is laid in world coordinates, so it does not slide.
    void Place(int k, FrameScene* scene) const;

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
