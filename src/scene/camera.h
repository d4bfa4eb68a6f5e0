// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Cameras and camera rigs. A Camera is a pinhole (eye, target, up, vertical field of view); a rig
// says how to place one:
//  - kFit (default): keeps the actors large, framed still when they stay in place and followed
//    when they travel (scene/framing.h plans it over the whole render). Without an explicit
//    azimuth it turns toward the side to see a long path across.
//  - kOrbit: looks at `target` (default: the clip's box centre) from azimuth/elevation/distance.
//  - kFollow: as kFit, but always following.
//  - kLookAt: a fixed eye and target.
// Azimuth is measured from +z (the way CMU subjects face) toward +x, in degrees; elevation up
// from the floor, in degrees. Distances in metres.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "anim/clip.h"
#include "anim/skeleton.h"
#include "anim/time_map.h"
#include "core/expected.h"
#include "math/rotation.h"

namespace mocap::scene {

// Largest coordinate, in metres, of a point or an offset a render is given (camera eye and
// target, actor and ghost offsets, the ball's offset) and largest camera distance: the README's
// position limit, as for bones and the root (anim::kMaxBoneLengthM), so that every sum of them
// stays finite and far from float's range.
inline constexpr double kMaxCoordinateM = anim::kMaxBoneLengthM;
// Nearest an eye may be to its target, in metres (also the smallest camera distance).
inline constexpr double kMinEyeDistanceM = 1e-6;

struct Camera {
    math::Vec3 eye{0, 1.5, 5};
    math::Vec3 target{0, 1, 0};
    math::Vec3 up{0, 1, 0};
    double fov_y_deg = 35.0;
    double near_m = 0.05;
    double far_m = 400.0;

    // The world-to-eye matrix. `up` need not be orthogonal to the view direction; where it is
    // parallel to it (a camera looking straight down or up), the image's up is -z looking down
    // and +z looking up (the side of the floor away from, or toward, an eye at +z). The eye
    // must be at least kMinEyeDistanceM from the target.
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
};

// Joint positions over a whole clip, sampled every few source frames, for rigs and shadows.
Bounds ClipBounds(const anim::Skeleton& skeleton, const anim::Clip& clip);

// Which way a fit, orbit or follow rig looks at `bounds` (the whole render's box): `dir` points
// from the target toward the eye (unit), `up` is the image's up. A rig looking straight down or
// up (elevation +-90) keeps its azimuth: the image's up points away from (down) or toward (up)
// the azimuth's side, as at an elevation just short of it.
struct RigView {
    math::Vec3 dir;
    math::Vec3 up;
};
RigView ViewOf(const CameraRig& rig, const Bounds& bounds);

// The camera `distance` metres from `target` along `view`, with the rig's field of view.
Camera PlaceCamera(const CameraRig& rig, const RigView& view, const math::Vec3& target,
                   double distance);

// The camera of a fixed rig on `bounds` (the first actor's box for orbit and lookat; the box
// to frame for fit and follow, seen still). `aspect` is the image's width / height.
Camera EvaluateRig(const CameraRig& rig, const Bounds& bounds, double aspect);

// Checks what only the clip can tell: a kLookAt rig whose eye would be (within
// kMinEyeDistanceM of) its target, one of them being the default, the clip's box centre.
// Fails with kUsage; the message reads after "eye" ("is [0, 1, 0], the clip's centre ...").
core::Expected<void> CheckRig(const CameraRig& rig, const Bounds& bounds);

}  // namespace mocap::scene
