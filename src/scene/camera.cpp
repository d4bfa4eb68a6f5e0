// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/camera.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"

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

// The distance from `target` along `dir` at which all eight corners of `bounds` fall inside the
// view (with a 6% margin on each side): tighter than a bounding sphere, so a long box seen end
// on (a throw's flight along the view) does not push the camera far away.
double FitBoxDistance(const Bounds& bounds, const math::Vec3& target, const math::Vec3& dir,
                      const math::Vec3& rig_up, double fov_y_deg, double aspect) {
    const math::Vec3 forward = -dir;
    const math::Vec3 right = forward.cross(rig_up).normalized();
    const math::Vec3 up = right.cross(forward);
    const double tan_v = std::tan(math::DegToRad(fov_y_deg) / 2) / 1.06;
    const double tan_h = tan_v * aspect;
    double distance = FitDistance(0.5, fov_y_deg, aspect);  // never closer than a 1 m box
    for (int corner = 0; corner < 8; ++corner) {
        const math::Vec3 c((corner & 1) ? bounds.max.x() : bounds.min.x(),
                           (corner & 2) ? bounds.max.y() : bounds.min.y(),
                           (corner & 4) ? bounds.max.z() : bounds.min.z());
        const math::Vec3 rel = c - target;
        const double toward_eye = rel.dot(dir);
        distance = std::max({distance, toward_eye + std::abs(rel.dot(right)) / tan_h,
                             toward_eye + std::abs(rel.dot(up)) / tan_v});
    }
    return distance;
}

// A box filter of the root path over [s - half_width, s + half_width] (9 taps); no allocation.
math::Vec3 SmoothedRoot(const anim::Skeleton& skeleton, const anim::Clip& clip, double s,
                        double half_width) {
    constexpr int kTaps = 9;
    math::Vec3 sum = math::Vec3::Zero();
    for (int i = 0; i < kTaps; ++i) {
        const double t = s + half_width * (2.0 * i / (kTaps - 1) - 1.0);
        sum += skeleton.root_position() + anim::SampleRootTranslation(clip, t);
    }
    return sum / kTaps;
}

}  // namespace

Camera EvaluateRig(const CameraRig& rig, const anim::Skeleton& skeleton, const anim::Clip& clip,
                   const Bounds& bounds, double source_time_s, double aspect) {
    Camera camera;
    camera.fov_y_deg = rig.fov_y_deg;
    double azimuth_deg = rig.azimuth_deg;
    if (rig.kind == CameraRig::Kind::kFit && rig.auto_azimuth) {
        // A box over twice as long as it is wide (on the floor) is seen from its side: the
        // side view nearest the asked-for azimuth.
        const double along_x = bounds.size().x(), along_z = bounds.size().z();
        if (std::max(along_x, along_z) > 2 * std::max(std::min(along_x, along_z), 0.5)) {
            const double side = along_z > along_x ? 90.0 : 0.0;
            const double wanted = std::remainder(rig.azimuth_deg - side, 360.0);
            azimuth_deg = std::abs(wanted) <= 90 ? side : side + 180.0;
        }
    }
    const math::Vec3 dir = Direction(azimuth_deg, rig.elevation_deg);
    if (rig.kind != CameraRig::Kind::kLookAt) camera.up = RigUp(dir, azimuth_deg);
    switch (rig.kind) {
        case CameraRig::Kind::kFit:
        case CameraRig::Kind::kOrbit: {
            camera.target =
                rig.kind == CameraRig::Kind::kOrbit && rig.target ? *rig.target : bounds.center();
            const double distance =
                rig.kind == CameraRig::Kind::kOrbit && rig.distance_m
                    ? *rig.distance_m
                    : FitBoxDistance(bounds, camera.target, dir, camera.up, rig.fov_y_deg, aspect);
            camera.eye = camera.target + dir * distance;
            break;
        }
        case CameraRig::Kind::kFollow: {
            math::Vec3 root = SmoothedRoot(skeleton, clip, source_time_s, rig.follow_smoothing_s);
            camera.target = math::Vec3(root.x(), 0.5 * (bounds.min.y() + bounds.max.y()), root.z());
            const double height = bounds.size().y();
            const double distance =
                rig.distance_m ? *rig.distance_m
                               : FitDistance(std::max(0.75 * height, 0.5), rig.fov_y_deg, aspect);
            camera.eye = camera.target + dir * distance;
            break;
        }
        case CameraRig::Kind::kLookAt:
            camera.eye = rig.eye.value_or(bounds.center() + dir * 5.0);
            camera.target = rig.target.value_or(bounds.center());
            break;
    }
    camera.far_m = std::max(400.0, (camera.eye - camera.target).norm() * 20);
    return camera;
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
