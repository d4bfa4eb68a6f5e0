// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/euler_export.h"

#include <algorithm>
#include <cmath>

namespace mocap::anim {
namespace {

// Euler angles (radians, by axis) for a rotation that turns only about the axes in `mask`,
// nearest `near` if given, else each in (-pi, pi] (principal for three axes). One and two axes
// have closed forms; three use the general decomposition.
math::Vec3 ToAngles(const math::Quat& q, math::RotationOrder order, std::uint8_t mask,
                    const math::Vec3* near) {
    math::Vec3 angles = math::Vec3::Zero();
    int free[3];
    int count = 0;
    for (int axis : math::AxesOf(order)) {
        if (mask & (1u << axis)) free[count++] = axis;
    }
    if (count == 3) return math::ChooseEuler(q, order, near);
    if (count == 1) {
        angles[free[0]] = 2.0 * std::atan2(q.vec()[free[0]], q.w());
    } else if (count == 2) {
        const math::TwoAxisAngles two = math::NearestTwoAxisAngles(q, free[0], free[1]);
        angles[free[0]] = two.first;
        angles[free[1]] = two.second;
    }
    for (int i = 0; i < count; ++i) {
        const int a = free[i];
        angles[a] = math::NearestEquivalentAngle(angles[a], near ? (*near)[a] : 0.0);
    }
    return angles;
}

}  // namespace

EulerExporter::EulerExporter(const Skeleton& skeleton, ChannelLayout layout, bool degrees)
    : skeleton_(skeleton), previous_angles_(skeleton.num_bones(), math::Vec3::Zero()) {
    CHECK_EQ(static_cast<int>(layout.offsets.size()), skeleton.num_bones());
    motion_.layout = std::move(layout);
    motion_.angles_in_degrees = degrees;
}

void EulerExporter::Append(const LocalPose& pose, std::span<const double> reference) {
    const std::size_t row = motion_.layout.channels_per_frame;
    motion_.values.resize(motion_.values.size() + row, 0.0);
    Convert(pose, reference, std::span<double>(motion_.values).last(row));
    ++motion_.num_frames;
}

void EulerExporter::Convert(const LocalPose& pose, std::span<const double> reference,
                            std::span<double> out) {
    const int n = skeleton_.num_bones();
    const int row = motion_.layout.channels_per_frame;
    CHECK_EQ(static_cast<int>(out.size()), row);
    const double angle_scale = motion_.angles_in_degrees ? 180.0 / math::kPi : 1.0;
    const double length_scale = 1.0 / skeleton_.scale();
    const bool seed = !has_previous_ && static_cast<int>(reference.size()) == row;
    std::fill(out.begin(), out.end(), 0.0);
    for (int b = 0; b < n; ++b) {
        const BoneInfo& info = skeleton_.bone(b);
        const int offset = motion_.layout.offsets[info.file_index];
        if (seed) {
            math::Vec3& near = previous_angles_[b];
            for (std::size_t c = 0; c < info.dofs.size(); ++c) {
                if (IsRotation(info.dofs[c]))
                    near[AxisOf(info.dofs[c])] = reference[offset + c] / angle_scale;
            }
        }
        const bool follow = has_previous_ || seed;
        const math::Vec3 angles =
            ToAngles(pose.rotations[b], info.order, skeleton_.rotation_axes()[b],
                     follow ? &previous_angles_[b] : nullptr);
        previous_angles_[b] = angles;
        const math::Vec3& t = pose.translations[b];
        for (std::size_t c = 0; c < info.dofs.size(); ++c) {
            const Channel ch = info.dofs[c];
            double v;
            if (IsRotation(ch)) {
                v = angles[AxisOf(ch)] * angle_scale;
            } else if (IsTranslation(ch)) {
                v = t[AxisOf(ch)] * length_scale;
            } else {
                v = pose.length_deltas[b] * length_scale;
            }
            out[offset + c] = v;
        }
    }
    has_previous_ = true;
}

RawMotion EulerExporter::Take(int first_frame_number) {
    RawMotion m = std::move(motion_);
    m.first_frame_number = first_frame_number;
    motion_ = RawMotion{};
    motion_.layout = m.layout;
    motion_.angles_in_degrees = m.angles_in_degrees;
    has_previous_ = false;
    return m;
}

}  // namespace mocap::anim
