// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/camera.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "anim/forward_kinematics.h"

namespace mocap::scene {

Eigen::Matrix4d Camera::View() const {
    const math::Vec3 f = (target - eye).normalized();
    math::Vec3 s = f.cross(up);
    if (!(s.norm() > 1e-9 * up.norm())) {
        // Looking along `up` (straight down or up): any up across the view is as good; this
        // one is what an elevation just short of vertical gives at azimuth 0.
        s = f.cross(math::Vec3(0, 0, f.y() < 0 ? -1 : 1));
    }
    s.normalize();
    const math::Vec3 u = s.cross(f);
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.row(0) << s.x(), s.y(), s.z(), -s.dot(eye);
    m.row(1) << u.x(), u.y(), u.z(), -u.dot(eye);
    m.row(2) << -f.x(), -f.y(), -f.z(), f.dot(eye);
    return m;
}

Eigen::Matrix4d Camera::Projection(double aspect, bool flip_y) const {
    const double t = 1.0 / std::tan(math::DegToRad(fov_y_deg) / 2);
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = t / aspect;
    p(1, 1) = flip_y ? -t : t;
    p(2, 2) = -(far_m + near_m) / (far_m - near_m);
    p(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
    p(3, 2) = -1.0;
    return p;
}

Bounds ClipBounds(const anim::Skeleton& skeleton, const anim::Clip& clip) {
    anim::LocalPose local(skeleton);
    anim::WorldPose world(skeleton);
    Bounds b;
    bool first = true;
    const int step = std::max(1, clip.num_frames() / 200);
    for (int f = 0; f < clip.num_frames(); f += step) {
        clip.GetFrame(skeleton, f, &local);
        anim::ForwardKinematics(skeleton, local, &world);
        for (const math::Vec3& p : world.positions) {
            if (first) {
                b.min = b.max = p;
                first = false;
            }
            b.Extend(p);
        }
    }
    b.min.y() = std::min(b.min.y(), 0.0);  // include the floor under the actor
    return b;
}

namespace {

math::Vec3 Direction(double azimuth_deg, double elevation_deg) {
    const double az = math::DegToRad(azimuth_deg);
    const double el = math::DegToRad(elevation_deg);
    return {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
}

// The image's up for a rig looking along -dir from `azimuth_deg`: +y, or where `dir` is vertical
// (to rounding: elevation +-90) the azimuth's horizontal direction, away from it looking down
// and toward it looking up, as at an elevation just short of vertical.
math::Vec3 RigUp(const math::Vec3& dir, double azimuth_deg) {
    if (dir.cross(math::Vec3::UnitY()).norm() >= 1e-6) return math::Vec3::UnitY();
    const double az = math::DegToRad(azimuth_deg);
    const math::Vec3 side(std::sin(az), 0, std::cos(az));
    return dir.y() > 0 ? math::Vec3(-side) : side;
}

// The distance at which a sphere of `radius` fills the smaller field of view.
double FitDistance(double radius, double fov_y_deg, double aspect) {
    const double half_y = math::DegToRad(fov_y_deg) / 2;
    const double half_x = std::atan(std::tan(half_y) * aspect);
    return radius / std::sin(std::min(half_x, half_y));
}

// kFit's azimuth: a box over twice as long as it is wide (on the floor) is seen from its side,
// the side view nearest the asked-for azimuth, unless an azimuth was given.
double RigAzimuth(const CameraRig& rig, const Bounds& bounds) {
    if (rig.kind == CameraRig::Kind::kOrbit || !rig.auto_azimuth) return rig.azimuth_deg;
    const double along_x = bounds.size().x(), along_z = bounds.size().z();
    if (!(std::max(along_x, along_z) > 2 * std::max(std::min(along_x, along_z), 0.5))) {
        return rig.azimuth_deg;
    }
    const double side = along_z > along_x ? 90.0 : 0.0;
    const double wanted = std::remainder(rig.azimuth_deg - side, 360.0);
    return std::abs(wanted) <= 90 ? side : side + 180.0;
}

// The share of the image's half-width and half-height that EvaluateRig's fit of a box leaves
// around it, on each side (scene/framing.h has its own margin for the default camera).
constexpr double kFitMargin = 0.06;

// The least distance from `target` along `view.dir` at which all eight corners of `box` fall
// inside the view with the fit margin (never closer than a 1 m box needs): tighter than a
// bounding sphere, so a long box seen end on does not push the camera far away.
double FitBoxDistance(const Bounds& box, const math::Vec3& target, const RigView& view,
                      double fov_y_deg, double aspect) {
    const math::Vec3 forward = -view.dir;
    const math::Vec3 right = forward.cross(view.up).normalized();
    const math::Vec3 up = right.cross(forward);
    const double tan_v = std::tan(math::DegToRad(fov_y_deg) / 2) / (1 + kFitMargin);
    const double tan_h = tan_v * aspect;
    double distance = FitDistance(0.5, fov_y_deg, aspect);
    for (int corner = 0; corner < 8; ++corner) {
        const math::Vec3 c((corner & 1) ? box.max.x() : box.min.x(),
                           (corner & 2) ? box.max.y() : box.min.y(),
                           (corner & 4) ? box.max.z() : box.min.z());
        const math::Vec3 rel = c - target;
        const double toward_eye = rel.dot(view.dir);
        distance = std::max({distance, toward_eye + std::abs(rel.dot(right)) / tan_h,
                             toward_eye + std::abs(rel.dot(up)) / tan_v});
    }
    return distance;
}

}  // namespace

RigView ViewOf(const CameraRig& rig, const Bounds& bounds) {
    const double azimuth_deg = RigAzimuth(rig, bounds);
    const math::Vec3 dir = Direction(azimuth_deg, rig.elevation_deg);
    return {dir, RigUp(dir, azimuth_deg)};
}

Camera PlaceCamera(const CameraRig& rig, const RigView& view, const math::Vec3& target,
                   double distance) {
    Camera camera;
    camera.fov_y_deg = rig.fov_y_deg;
    camera.up = view.up;
    camera.target = target;
    camera.eye = target + view.dir * distance;
    camera.far_m = std::max(400.0, distance * 20);
    return camera;
}

Camera EvaluateRig(const CameraRig& rig, const Bounds& bounds, double aspect) {
    if (rig.kind == CameraRig::Kind::kLookAt) {
        Camera camera;
        camera.fov_y_deg = rig.fov_y_deg;
        camera.eye =
            rig.eye.value_or(bounds.center() + Direction(rig.azimuth_deg, rig.elevation_deg) * 5.0);
        camera.target = rig.target.value_or(bounds.center());
        camera.far_m = std::max(400.0, (camera.eye - camera.target).norm() * 20);
        return camera;
    }
    const RigView view = ViewOf(rig, bounds);
    const bool orbit = rig.kind == CameraRig::Kind::kOrbit;
    const math::Vec3 target = orbit && rig.target ? *rig.target : bounds.center();
    const double distance = orbit && rig.distance_m
                                ? *rig.distance_m
                                : FitBoxDistance(bounds, target, view, rig.fov_y_deg, aspect);
    return PlaceCamera(rig, view, target, distance);
}

core::Expected<void> CheckRig(const CameraRig& rig, const Bounds& bounds) {
    if (rig.kind != CameraRig::Kind::kLookAt) return {};
    // As EvaluateRig places them.
    const math::Vec3 eye =
        rig.eye.value_or(bounds.center() + Direction(rig.azimuth_deg, rig.elevation_deg) * 5.0);
    const math::Vec3 target = rig.target.value_or(bounds.center());
    if ((eye - target).norm() >= kMinEyeDistanceM) return {};
    auto show = [](const math::Vec3& p) {
        return fmt::format("[{}, {}, {}]", p.x(), p.y(), p.z());
    };
    return core::Error(
        core::ErrorKind::kUsage,
        fmt::format("eye {} and target {}{} are the same point (expected an eye at least {:g} m "
                    "from the target)",
                    show(eye), show(target), rig.target ? "" : " (the clip's centre)",
                    kMinEyeDistanceM));
}

}  // namespace mocap::scene
