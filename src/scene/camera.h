// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Cameras and camera rigs. A Camera is a pinhole (eye, target, up, vertical field of view); a rig
// computes one for an output frame as a pure function of the clip and the frame's source time,
// so every frame renders on its own:
//  - kFit (default): frames the bounding box of the whole clip from (azimuth, elevation); fixed.
//    Without an explicit azimuth it may turn toward the side to see a long box across.
//  - kOrbit: looks at `target` (default: the clip's box centre) from azimuth/elevation/distance.
//  - kFollow: like orbit around a smoothed root path (a box filter over +-smoothing seconds of
//    source time around the frame), so the actor stays in view without jitter.
//  - kLookAt: a fixed eye and target.
// Azimuth is measured from +z (the way CMU subjects face) toward +x, in degrees; elevation up
// from the floor, in degrees. Distances in metres.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "anim/clip.h"
#include "anim/time_map.h"
#include "math/rotation.h"

namespace mocap::scene {

struct Camera {
    math::Vec3 eye{0, 1.5, 5};
    math::Vec3 target{0, 1, 0};
    math::Vec3 up{0, 1, 0};
    double fov_y_deg = 35.0;
    double near_m = 0.05;
    double far_m = 400.0;

    Eigen::Matrix4d View() const;
    // OpenGL clip space; flip_y renders rows top-down for readback without a CPU flip.
    Eigen::Matrix4d Projection(double aspect, bool flip_y) const;
};

struct Bounds {
    math::Vec3 min{0, 0, 0};
    math::Vec3 max{0, 0, 0};
    math::Vec3 center() const { return 0.5 * (min + max); }
    math::Vec3 size() const { return max - min; }
    void Extend(const math::Vec3& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
};

struct CameraRig {
    enum class Kind { kFit, kOrbit, kFollow, kLookAt };
    Kind kind = Kind::kFit;
    double azimuth_deg = 35.0;
    // kFit only: when no azimuth was asked for and the box is over twice as long as it is wide
    // on the floor (a run, a throw's flight), view it from the side nearest azimuth_deg, across
    // rather than end on.
    bool auto_azimuth = true;
    double elevation_deg = 12.0;
    std::optional<double> distance_m;  // orbit/follow; default: fits the clip's box
    std::optional<math::Vec3> target;  // orbit/lookat; default: the clip's box centre
    std::optional<math::Vec3> eye;     // lookat
    double fov_y_deg = 35.0;
    double follow_smoothing_s = 0.5;  // half-width of the follow rig's box filter
};

// Joint positions over a whole clip, sampled every few source frames, for rigs and shadows.
Bounds ClipBounds(const anim::Skeleton& skeleton, const anim::Clip& clip);

// The camera for source time `source_time_s` (only kFollow depends on it). `aspect` is width /
// height of the image; `bounds` the whole clip's box (ClipBounds).
Camera EvaluateRig(const CameraRig& rig, const anim::Skeleton& skeleton, const anim::Clip& clip,
                   const Bounds& bounds, double source_time_s, double aspect);

}  // namespace mocap::scene
