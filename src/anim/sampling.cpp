// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mocap::anim {

ClipPosition PositionInClip(const Clip& clip, double source_time_s) {
    const int last = clip.num_frames() - 1;
    // NaN clamps to frame 0 (std::clamp would pass it through).
    double x = source_time_s * clip.fps();
    x = x > 0 ? std::min(x, static_cast<double>(last)) : 0.0;
    const double nearest = std::round(x);
    if (std::abs(x - nearest) < 1e-9) x = nearest;  // frame times round-trip exactly
    ClipPosition p{static_cast<int>(std::floor(x)), 0.0};
    p.weight = x - p.frame;
    if (p.frame >= last) p = {last, 0.0};
    return p;
}

math::Vec3 SampleRootTranslation(const Clip& clip, double source_time_s) {
    const ClipPosition p = PositionInClip(clip, source_time_s);
    const math::Vec3& a = clip.translations(p.frame)[0];
    if (p.weight == 0.0) return a;
    return (1.0 - p.weight) * a + p.weight * clip.translations(p.frame + 1)[0];
}

void SampleClip(const Skeleton& skeleton, const Clip& clip, double source_time_s, LocalPose* pose) {
    const ClipPosition p = PositionInClip(clip, source_time_s);
    const int i = p.frame;
    const double r = p.weight;
    if (r == 0.0) {
        clip.GetFrame(skeleton, i, pose);
        return;
    }
    CHECK_EQ(skeleton.num_bones(), clip.num_bones());
    const auto ra = clip.rotations(i);
    const auto rb = clip.rotations(i + 1);
    const auto axes = skeleton.rotation_axes();
    for (int b = 0; b < clip.num_bones(); ++b) {
        // Eigen's slerp takes the short arc.
        math::Quat q = ra[b].slerp(r, rb[b]).normalized();
        if (axes[b] != 0 && axes[b] != 7 && (axes[b] & (axes[b] - 1)) != 0) {
            q = ProjectToRotationAxes(q, axes[b], skeleton.bone(b).order);  // two dofs
        }
        pose->rotations[b] = q;
    }
    const auto ta = clip.translations(i);
    const auto tb = clip.translations(i + 1);
    const auto translating = skeleton.translating_bones();
    for (std::size_t k = 0; k < translating.size(); ++k) {
        pose->translations[translating[k]] = (1.0 - r) * ta[k] + r * tb[k];
    }
    const auto la = clip.length_deltas(i);
    const auto lb = clip.length_deltas(i + 1);
    const auto lengthening = skeleton.lengthening_bones();
    for (std::size_t k = 0; k < lengthening.size(); ++k) {
        pose->length_deltas[lengthening[k]] = (1.0 - r) * la[k] + r * lb[k];
    }
}

math::Quat ProjectToRotationAxes(const math::Quat& q, std::uint8_t axes_mask,
                                 math::RotationOrder order) {
    if (axes_mask == 0) return math::Quat::Identity();
    if (axes_mask == 7) return q;
    int free[3];
    int count = 0;
    for (int axis : math::AxesOf(order)) {
        if (axes_mask & (1u << axis)) free[count++] = axis;
    }
    if (count == 1) {
        // The twist about the one free axis (the swing-twist decomposition's twist).
        math::Quat twist(q.w(), 0, 0, 0);
        twist.vec()[free[0]] = q.vec()[free[0]];
        const double norm = twist.norm();
        return norm > 0 ? math::Quat(twist.coeffs() / norm) : math::Quat::Identity();
    }
    // Two axes, in application order: the nearest rotation of that form, in closed form.
    return math::TwoAxisRotation(math::NearestTwoAxisAngles(q, free[0], free[1]), free[0], free[1]);
}

}  // namespace mocap::anim
