// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/trails.h"

#include <algorithm>
#include <cmath>

namespace mocap::scene {
namespace {

// Radii as fractions of the skeleton's size: a trail's tube, a footprint's stroke.
constexpr double kTrailRadius = 0.0055;
constexpr double kMarkRadius = 0.011;

Eigen::Vector3f F(const math::Vec3& p) { return p.cast<float>(); }

}  // namespace

void OverlayTimes(double s, double window_s, std::vector<double>* out) {
    out->clear();
    out->push_back(s);
    const double oldest = std::max(s - window_s, 0.0);
    // The grid times strictly below s (a time on the grid is s itself).
    for (double k = std::ceil(s / kOverlayStepS) - 1; k * kOverlayStepS >= oldest - 1e-9; --k) {
        if (k < 0) break;
        out->push_back(k * kOverlayStepS);
    }
}

float AgeOpacity(double age_s, double window_s) {
    const double fresh = 1.0 - std::clamp(age_s / window_s, 0.0, 1.0);
    return static_cast<float>(0.85 * fresh);
}

bool Planted(const math::Vec3& now, const math::Vec3& before, double dt_s, double height_m,
             double speed_mps) {
    return now.y() <= height_m && dt_s > 0 && (now - before).norm() / dt_s <= speed_mps;
}

void AppendOverlay(const Overlay& overlay, const std::vector<double>& times,
                   const std::vector<std::vector<math::Vec3>>& positions,
                   std::vector<Capsule>* out) {
    const double now = times.front();
    const auto trail_r = static_cast<float>(kTrailRadius * overlay.size_m);
    for (std::size_t i = 0; i + 1 < times.size(); ++i) {
        const float opacity = AgeOpacity(now - times[i + 1], overlay.window_s);
        if (opacity <= 0.01f) break;
        for (const TrailJoint& t : overlay.trails) {
            out->push_back({F(positions[i][t.joint]), F(positions[i + 1][t.joint]), trail_r,
                            t.color, 0.2f, opacity});
        }
    }
    const auto mark_r = static_cast<float>(kMarkRadius * overlay.size_m);
    const double toe_h = kToeContactHeight * overlay.size_m;
    const double heel_h = kHeelContactHeight * overlay.size_m;
    const double speed = kContactSpeed * overlay.size_m;
    for (std::size_t i = 0; i + 1 < times.size(); ++i) {
        const float opacity = AgeOpacity(now - times[i], overlay.window_s);
        if (opacity <= 0.01f) break;
        const double dt = times[i] - times[i + 1];
        for (const Foot& f : overlay.feet) {
            const auto& p = positions[i];
            const auto& q = positions[i + 1];
            if (!Planted(p[f.toe], q[f.toe], dt, toe_h, speed) &&
                !Planted(p[f.heel], q[f.heel], dt, heel_h, speed)) {
                continue;
            }
            // A stroke lying on the floor, mostly sunk into it: it reads as a mark.
            const float y = 0.35f * mark_r;
            const Eigen::Vector3f heel(static_cast<float>(p[f.heel].x()), y,
                                       static_cast<float>(p[f.heel].z()));
            const Eigen::Vector3f toe(static_cast<float>(p[f.toe].x()), y,
                                      static_cast<float>(p[f.toe].z()));
            out->push_back({heel, toe, mark_r, f.color, 0.1f, opacity});
        }
    }
}

}  // namespace mocap::scene
