// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/trails.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "anim/body_parts.h"
#include "anim/bone_roles.h"
#include "core/error.h"

namespace mocap::scene {
namespace {

// Radii as fractions of the skeleton's size: a trail's tube, a footprint's stroke.
constexpr double kTrailRadius = 0.0055;
constexpr double kMarkRadius = 0.011;

Eigen::Vector3f F(const math::Vec3& p) { return p.cast<float>(); }

}  // namespace

double OverlayStep(double window_s) { return std::max(kOverlayStepS, window_s / kMaxOverlaySteps); }

void OverlayTimes(double s, double window_s, std::vector<double>* out) {
    out->clear();
    out->push_back(s);
    const double step = OverlayStep(window_s);
    const double oldest = std::max(s - window_s, 0.0);
    // The grid times strictly below s (a time on the grid is s itself).
    for (double k = std::ceil(s / step) - 1; k >= 0 && k * step >= oldest - 1e-9; --k) {
        out->push_back(k * step);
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

core::Expected<std::vector<int>> TrailJoints(const anim::Skeleton& skeleton,
                                             const std::string& name) {
    using anim::BodyPart;
    struct Named {
        std::string_view name;
        std::vector<BodyPart> parts;
    };
    const Named kParts[] = {{"hands", {BodyPart::kLeftHand, BodyPart::kRightHand}},
                            {"feet", {BodyPart::kLeftFoot, BodyPart::kRightFoot}},
                            {"head", {BodyPart::kHead}},
                            {"left-hand", {BodyPart::kLeftHand}},
                            {"right-hand", {BodyPart::kRightHand}},
                            {"left-foot", {BodyPart::kLeftFoot}},
                            {"right-foot", {BodyPart::kRightFoot}}};
    if (name == "root") return std::vector<int>{0};
    if (const int bone = skeleton.Find(name); bone >= 0) return std::vector<int>{bone};
    for (const Named& n : kParts) {
        if (n.name != name) continue;
        std::vector<int> joints;
        for (const BodyPart part : n.parts) {
            const int bone = anim::FindBodyPart(skeleton, part);
            if (bone < 0) {
                return core::Error(core::ErrorKind::kUsage,
                                   fmt::format("trail {}: no bone of the skeleton is found as "
                                               "its {} (expected a bone name instead)",
                                               name, anim::ToString(part)));
            }
            joints.push_back(bone);
        }
        return joints;
    }
    return core::Error(
        core::ErrorKind::kUsage,
        fmt::format("trail bone '{}' is not in the skeleton (expected a bone "
                    "name, or root, hands, feet, head, left-hand, right-hand, "
                    "left-foot, right-foot)",
                    core::OneLine(name.size() > 60 ? name.substr(0, 57) + "..." : name)));
}

core::Expected<Overlay> MakeOverlay(const anim::Skeleton& skeleton, const ActorStyle& style,
                                    const std::vector<std::string>& trail_bones, double window_s,
                                    bool contacts) {
    Overlay overlay;
    const std::vector<anim::BoneRole> roles = anim::ClassifyBones(skeleton);
    const auto color_of = [&](int joint) {
        switch (roles[joint].side) {
            case anim::BodySide::kLeft:
                return style.left;
            case anim::BodySide::kRight:
                return style.right;
            default:
                return Eigen::Vector3f(style.centre * 0.45f);  // darker: a line must show
        }
    };
    overlay.size_m = SkeletonSize(skeleton);
    overlay.window_s = window_s;
    for (const std::string& name : trail_bones) {
        MOCAP_ASSIGN_OR_RETURN(const std::vector<int> joints, TrailJoints(skeleton, name));
        for (const int j : joints) overlay.trails.push_back({j, color_of(j)});
    }
    if (!contacts) return overlay;
    for (const anim::BodyPart part : {anim::BodyPart::kLeftFoot, anim::BodyPart::kRightFoot}) {
        const int toe = anim::FindBodyPart(skeleton, part);
        if (toe <= 0) continue;
        // The heel: the end of the shin above the foot, else the foot bone's start.
        int heel = skeleton.parents()[toe];
        for (int b = toe; b > 0; b = skeleton.parents()[b]) {
            if (roles[b].bone_class == anim::BoneClass::kShin) {
                heel = b;
                break;
            }
        }
        overlay.feet.push_back({heel, toe, color_of(toe)});
    }
    return overlay;
}

}  // namespace mocap::scene
