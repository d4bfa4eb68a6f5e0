// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "sim/ball.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"

namespace mocap::sim {
namespace {

using math::Vec3;

// The held point's world position at source time s (samples the clip and runs FK).
struct HeldSampler {
    const anim::Skeleton& skeleton;
    const anim::Clip& clip;
    const BallFlight& ball;
    anim::LocalPose local{skeleton};
    anim::WorldPose world{skeleton};

    Vec3 operator()(double s) {
        anim::SampleClip(skeleton, clip, s, &local);
        anim::ForwardKinematics(skeleton, local, &world);
        return ball.HeldPosition(world);
    }
};

// Seconds until a ball at height y0 (above the floor contact height yf) moving up at vy lands.
double TimeToLand(double y0, double vy, double yf, double g) {
    const double h = y0 - yf;
    if (h <= 0 && vy <= 0) return 0.0;
    return (vy + std::sqrt(std::max(0.0, vy * vy + 2 * g * h))) / g;
}

// The automatic release (see ball.h); nullopt when the clip is too short.
std::optional<double> FindRelease(const std::vector<Vec3>& held, double fps, double g,
                                  double contact_y) {
    const int n = static_cast<int>(held.size());
    if (n < 5) return std::nullopt;
    auto velocity = [&](int f) { return (held[f + 1] - held[f - 1]) * (fps / 2); };
    // 1. The push: the frame whose velocity would carry the ball farthest horizontally.
    int push = -1;
    double best_range = -1;
    for (int f = 1; f + 1 < n; ++f) {
        const Vec3 v = velocity(f);
        const double t = TimeToLand(held[f].y(), v.y(), contact_y, g);
        const double range = std::hypot(v.x(), v.z()) * t;
        if (range > best_range) {
            best_range = range;
            push = f;
        }
    }
    if (push < 0) return std::nullopt;  // every range was NaN (a subnormal g): no push found
    // 2. From there, the first sustained separation: the hand decelerates along its motion by
    //    more than g/2 beyond free fall, for 40 ms.
    const Vec3 gravity(0, -g, 0);
    const int sustain = std::max(2, static_cast<int>(std::lround(0.040 * fps)));
    auto separating = [&](int f) {
        if (f < 2 || f + 2 >= n) return false;
        const Vec3 v = velocity(f);
        const double speed = v.norm();
        if (speed < 1e-6) return false;
        const Vec3 a = (held[f + 2] - 2 * held[f] + held[f - 2]) * (fps * fps / 4);
        return (a - gravity).dot(v / speed) < -g / 2;
    };
    for (int f = std::max(push, 2); f + 2 < n; ++f) {
        int run = 0;
        while (run < sustain && separating(f + run)) ++run;
        if (run == sustain) return f / fps;
    }
    return push / fps;
}

}  // namespace

std::string HandBoneNames(const anim::Skeleton& skeleton) {
    std::string names;
    for (int b = 0; b < skeleton.num_bones(); ++b) {
        const std::string& name = skeleton.bone(b).name;
        for (const char* part : {"hand", "finger", "thumb", "wrist"}) {
            if (name.find(part) != std::string::npos) {
                names += (names.empty() ? "" : ", ") + name;
                break;
            }
        }
    }
    return names.empty() ? "none" : names;
}

Vec3 BallFlight::HeldPosition(const anim::WorldPose& pose) const {
    const Vec3 start = parent_ >= 0 ? pose.positions[parent_] : pose.positions[bone_];
    const Vec3 mid = 0.5 * (start + pose.positions[bone_]);
    return mid + pose.orientations[bone_] * params_.offset;
}

core::Expected<void> BallParams::Validate() const {
    auto usage = [](std::string message) {
        return core::Error(core::ErrorKind::kUsage, std::move(message));
    };
    if (!(radius_m > 0 && radius_m <= kMaxBallRadius)) {
        return usage(
            fmt::format("ball radius {} m is outside 0..{:g} m (expected 0 < radius <= {:g} m)",
                        radius_m, kMaxBallRadius, kMaxBallRadius));
    }
    if (!(gravity >= 0 && gravity <= kMaxGravity)) {
        return usage(fmt::format("gravity {} m/s² is outside 0..{:g} m/s²", gravity, kMaxGravity));
    }
    if (!(restitution >= 0 && restitution <= kMaxRestitution)) {
        return usage(
            fmt::format("restitution {} is outside 0..{:g} (expected the share of the vertical "
                        "speed kept per bounce)",
                        restitution, kMaxRestitution));
    }
    if (!offset.allFinite()) {
        return usage(
            fmt::format("ball offset {},{},{} m is not finite (expected metres in the bone's "
                        "frame)",
                        offset.x(), offset.y(), offset.z()));
    }
    return {};
}

core::Expected<BallFlight> BallFlight::Create(const anim::Skeleton& skeleton,
                                              const anim::Clip& clip, const BallParams& params) {
    MOCAP_TRY(params.Validate());
    BallFlight ball;
    ball.params_ = params;
    ball.bone_ = skeleton.Find(params.bone);
    if (ball.bone_ < 0) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("the skeleton has no bone '{}' to hold the ball (its hand "
                                       "bones: {}; hold it by one of them, or turn the ball off)",
                                       params.bone, HandBoneNames(skeleton)));
    }
    ball.parent_ = skeleton.parents()[ball.bone_];
    if (params.never_release || clip.num_frames() < 3) return ball;

    const double fps = clip.fps();
    HeldSampler held{skeleton, clip, ball};
    Release release;
    if (params.release_s) {
        if (!(*params.release_s >= 0 && *params.release_s <= clip.duration())) {
            return core::Error(core::ErrorKind::kUsage,
                               fmt::format("release at {} s is outside the clip (expected 0 to "
                                           "{:.4f} s)",
                                           *params.release_s, clip.duration()));
        }
        release.source_s = *params.release_s;
    } else {
        std::vector<Vec3> path(static_cast<std::size_t>(clip.num_frames()));
        for (int f = 0; f < clip.num_frames(); ++f) path[f] = held(f / fps);
        const auto found = FindRelease(path, fps, params.gravity, params.floor_y + params.radius_m);
        if (!found) return ball;
        release.source_s = *found;
        release.automatic = true;
    }
    // Central difference over one source frame (one-sided at the clip's ends).
    const double h = 1.0 / fps;
    const double s0 = std::max(0.0, release.source_s - h);
    const double s1 = std::min(clip.duration(), release.source_s + h);
    release.position = held(release.source_s);
    release.velocity = (held(s1) - held(s0)) / (s1 - s0);
    ball.release_ = release;

    // Free flight, bouncing until the bounces are too small to see, then at rest.
    const double g = params.gravity;
    const double contact_y = params.floor_y + params.radius_m;
    Arc arc{0.0, release.position, release.velocity};
    for (int bounce = 0; bounce < 64; ++bounce) {
        ball.arcs_.push_back(arc);
        if (g <= 0) return ball;  // no gravity: flies on forever
        const double t = TimeToLand(arc.p0.y(), arc.v0.y(), contact_y, g);
        Vec3 land = arc.p0 + arc.v0 * t;
        land.y() = contact_y;
        // A gravity so weak (a subnormal, say) that the landing time or place overflows: the ball
        // never lands in any representable time, so it flies on along this arc.
        if (!(std::isfinite(arc.t0 + t) && land.allFinite())) return ball;
        const double vy_in = arc.v0.y() - g * t;
        const double vy_out = -params.restitution * vy_in;
        // Stop when the next hop would rise less than a millimetre.
        if (vy_out * vy_out / (2 * g) < 1e-3) {
            ball.comes_to_rest_ = true;
            ball.rest_t_ = arc.t0 + t;
            ball.rest_position_ = land;
            return ball;
        }
        arc = Arc{arc.t0 + t, land, Vec3(arc.v0.x(), vy_out, arc.v0.z())};
    }
    ball.comes_to_rest_ = true;
    ball.rest_t_ = arc.t0;
    ball.rest_position_ = arc.p0;
    return ball;
}

Vec3 BallFlight::Position(double s, const anim::WorldPose& pose_at_s) const {
    if (!release_ || s <= release_->source_s) return HeldPosition(pose_at_s);
    const double t = s - release_->source_s;
    if (comes_to_rest_ && t >= rest_t_) return rest_position_;
    // The last arc that has started by t.
    auto it = std::upper_bound(arcs_.begin(), arcs_.end(), t,
                               [](double value, const Arc& a) { return value < a.t0; });
    const Arc& arc = *(it - 1);
    const double dt = t - arc.t0;
    return arc.p0 + arc.v0 * dt + Vec3(0, -0.5 * params_.gravity * dt * dt, 0);
}

}  // namespace mocap::sim
