// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/framing.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

#include "anim/forward_kinematics.h"

namespace mocap::scene {
namespace {

// Per sample, `centres` smoothed over a window of +-half_width samples: the value at the sample
// of a least-squares line through the window (its mean where the window is whole; near either
// end of a shot, where it is cut short, the line keeps a path at constant speed exact and the
// camera steady). A shot ends where the centre jumps by more than `cut_m` from one sample to
// the next (a loop starting its lap again, a cut in the clip): the camera cuts with it.
std::vector<math::Vec3> Smoothed(const std::vector<math::Vec3>& centres, int half_width,
                                 double cut_m) {
    const int n = static_cast<int>(centres.size());
    // Prefix sums of t, t^2, c and t*c over the samples (t: the sample's index).
    std::vector<double> st(n + 1, 0), stt(n + 1, 0);
    std::vector<math::Vec3> sc(n + 1, math::Vec3::Zero()), stc(n + 1, math::Vec3::Zero());
    for (int i = 0; i < n; ++i) {
        st[i + 1] = st[i] + i;
        stt[i + 1] = stt[i] + static_cast<double>(i) * i;
        sc[i + 1] = sc[i] + centres[i];
        stc[i + 1] = stc[i] + i * centres[i];
    }
    std::vector<math::Vec3> out(static_cast<std::size_t>(n));
    int shot_begin = 0;
    while (shot_begin < n) {
        int shot_end = shot_begin + 1;  // one past the shot's last sample
        while (shot_end < n && (centres[shot_end] - centres[shot_end - 1]).norm() <= cut_m) {
            ++shot_end;
        }
        for (int i = shot_begin; i < shot_end; ++i) {
            const int a = std::max(shot_begin, i - half_width);
            const int b = std::min(shot_end, i + half_width + 1);  // one past
            const double count = b - a;
            const double mean_t = (st[b] - st[a]) / count;
            const math::Vec3 mean_c = (sc[b] - sc[a]) / count;
            const double var_t = (stt[b] - stt[a]) / count - mean_t * mean_t;
            const math::Vec3 cov = (stc[b] - stc[a]) / count - mean_t * mean_c;
            out[i] = var_t > 1e-9 ? math::Vec3(mean_c + cov / var_t * (i - mean_t)) : mean_c;
        }
        shot_begin = shot_end;
    }
    return out;
}

// The closest camera looking along a fixed direction that holds a set of spheres (joints of
// radius `pad`) inside its view with the fit margin: each sphere bounds the eye's right and up
// coordinates from both sides, by a plane of the frustum, for a given depth, so the nearest depth
// and the centred eye have closed forms. Points are added relative to where the eye moves with
// them (a follow camera's target), so one eye offset fits every frame.
class ViewFit {
  public:
    ViewFit(const RigView& view, double fov_y_deg, double aspect, double pad)
        : forward_(-view.dir),
          right_(forward_.cross(view.up).normalized()),
          up_(right_.cross(forward_)),
          tan_v_(std::tan(math::DegToRad(fov_y_deg) / 2) / (1 + Framing::kMargin)),
          tan_h_(tan_v_ * aspect),
          pad_h_(pad * std::sqrt(1 + tan_h_ * tan_h_)),
          pad_v_(pad * std::sqrt(1 + tan_v_ * tan_v_)),
          pad_(pad) {}

    void Add(const math::Vec3& p) {
        const double a = p.dot(right_), b = p.dot(up_), c = p.dot(forward_);
        h_lo_ = std::max(h_lo_, a - tan_h_ * c + pad_h_);
        h_hi_ = std::min(h_hi_, a + tan_h_ * c - pad_h_);
        v_lo_ = std::max(v_lo_, b - tan_v_ * c + pad_v_);
        v_hi_ = std::min(v_hi_, b + tan_v_ * c - pad_v_);
        nearest_ = std::min(nearest_, c - pad_);
        depth_sum_ += c;
        ++count_;
    }

    // The eye (relative, as the points were added) and the mean depth of the points before it.
    std::pair<math::Vec3, double> Eye() const {
        constexpr double kMinDepthM = 0.5;  // the nearest sphere at least this far ahead
        const double depth = std::min({(h_hi_ - h_lo_) / (2 * tan_h_),
                                       (v_hi_ - v_lo_) / (2 * tan_v_), nearest_ - kMinDepthM});
        const math::Vec3 eye =
            right_ * (h_lo_ + h_hi_) / 2 + up_ * (v_lo_ + v_hi_) / 2 + forward_ * depth;
        return {eye, depth_sum_ / std::max(count_, 1) - depth};
    }

  private:
    math::Vec3 forward_, right_, up_;
    double tan_v_, tan_h_, pad_h_, pad_v_, pad_;
    double h_lo_ = -kInf, h_hi_ = kInf, v_lo_ = -kInf, v_hi_ = kInf, nearest_ = kInf;
    double depth_sum_ = 0;
    int count_ = 0;
    static constexpr double kInf = std::numeric_limits<double>::infinity();
};
// The camera at `eye` looking along the rig's view at a target `depth` metres ahead.
Camera Aim(const CameraRig& rig, const RigView& view, const math::Vec3& eye, double depth) {
    Camera camera = PlaceCamera(rig, view, eye - view.dir * depth, depth);
    camera.eye = eye;
    return camera;
}

}  // namespace

Framing Framing::Plan(Stage& stage, const CameraRig& rig, double aspect) {
    Framing f;
    f.rig_ = rig;
    f.stage_ = &stage;
    if (rig.kind == CameraRig::Kind::kOrbit || rig.kind == CameraRig::Kind::kLookAt) {
        f.still_ =
            EvaluateRig(rig, ClipBounds(stage.actor(0).skeleton, stage.actor(0).clip), aspect);
        return f;
    }
    double tallest = 0;
    for (int i = 0; i < stage.size(); ++i) {
        tallest = std::max(tallest, anim::RestHeight(stage.actor(i).skeleton));
    }
    const double pad = kPadShare * tallest;
    // The clock sampled: a lone actor's source frames (so that a warp changes when a pose is
    // shown, not how it is framed), else the output frames.
    f.by_source_ = stage.size() == 1;
    f.rate_ = f.by_source_ ? stage.actor(0).clip.fps() : stage.fps();
    const int count = std::max(f.by_source_ ? stage.actor(0).clip.num_frames() : stage.frames(), 1);
    f.step_ = (count + kMaxSamples - 1) / kMaxSamples;
    auto visit_sample = [&](int j, const std::function<void(const math::Vec3&)>& visit) {
        if (f.by_source_) {
            stage.ActorJointPositions(0, j * f.step_ / f.rate_, visit);
        } else {
            stage.JointPositions(j * f.step_, visit);
        }
    };
    const int samples = (count + f.step_ - 1) / f.step_;
    // First pass: each sample's box, for the path to follow and the side to look from.
    std::vector<math::Vec3> centres;
    for (int j = 0; j < samples; ++j) {
        Bounds b;
        bool first = true;
        visit_sample(j, [&](const math::Vec3& p) {
            if (first) b.min = b.max = p;
            first = false;
            b.Extend(p);
        });
        if (j == 0) f.box_ = b;
        f.box_.Extend(b.min);
        f.box_.Extend(b.max);
        centres.push_back(b.center());
    }
    f.box_.min -= math::Vec3::Constant(pad);
    f.box_.max += math::Vec3::Constant(pad);
    f.view_ = ViewOf(rig, f.box_);
    for (math::Vec3& c : centres) c.y() = f.box_.center().y();
    const double sample_s = f.step_ / f.rate_;
    f.track_ = Smoothed(centres, static_cast<int>(std::lround(kSmoothingS / sample_s)),
                        kCutSpeed * std::max(tallest, 0.1) * sample_s);
    // Second pass: every joint, fitted still and fitted around the moving target.
    ViewFit still(f.view_, rig.fov_y_deg, aspect, pad);
    ViewFit follow(f.view_, rig.fov_y_deg, aspect, pad);
    for (int j = 0; j < samples; ++j) {
        visit_sample(j, [&](const math::Vec3& p) {
            still.Add(p);
            follow.Add(p - f.track_[j]);
        });
    }
    const auto [still_eye, still_depth] = still.Eye();
    const auto [follow_eye, follow_depth] = follow.Eye();
    f.still_ = Aim(rig, f.view_, still_eye, still_depth);
    const bool always = rig.kind == CameraRig::Kind::kFollow;
    f.following_ = always || still_depth > kStillRatio * follow_depth;
    f.eye_offset_ =
        always && rig.distance_m ? math::Vec3(f.view_.dir * *rig.distance_m) : follow_eye;
    f.depth_ = always && rig.distance_m ? *rig.distance_m : follow_depth;
    return f;
}

Camera Framing::At(int k) const {
    if (!following_) return still_;
    const double t = by_source_ ? stage_->SourceTime(0, k) : k / stage_->fps();
    const int last = static_cast<int>(track_.size()) - 1;
    const double x = std::clamp(t * rate_ / step_, 0.0, static_cast<double>(last));
    const int i = std::min(static_cast<int>(x), last);
    const double w = x - i;
    const math::Vec3 at = (1 - w) * track_[i] + w * track_[std::min(i + 1, last)];
    return Aim(rig_, view_, at + eye_offset_, depth_);
}

void Framing::Place(int k, FrameScene* scene) const {
    scene->camera = At(k);
    if (following_) scene->floor_center = scene->camera.target;
}

}  // namespace mocap::scene
