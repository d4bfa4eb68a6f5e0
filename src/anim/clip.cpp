// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/clip.h"

#include <fmt/format.h>

#include <cmath>

namespace mocap::anim {

void Clip::GetFrame(const Skeleton& skeleton, int f, LocalPose* pose) const {
    CHECK(f >= 0 && f < num_frames_);
    CHECK_EQ(skeleton.num_bones(), num_bones_);
    const auto rot = rotations(f);
    std::copy(rot.begin(), rot.end(), pose->rotations.begin());
    const auto tr = translations(f);
    const auto translating = skeleton.translating_bones();
    for (int i = 0; i < num_translating_; ++i) pose->translations[translating[i]] = tr[i];
    const auto dl = length_deltas(f);
    const auto lengthening = skeleton.lengthening_bones();
    for (int i = 0; i < num_lengthening_; ++i) pose->length_deltas[lengthening[i]] = dl[i];
}

core::Expected<Clip> BuildClip(const Skeleton& skeleton, const RawMotion& motion, double fps) {
    if (!std::isfinite(fps) || fps <= 0) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("source fps {} is invalid (expected a number > 0)", fps));
    }
    if (motion.num_frames <= 0) {
        return core::Error(core::ErrorKind::kInput, "motion has no frames");
    }
    const RawMotion::LengthValue& largest = motion.largest_length;
    if (!(largest.size * skeleton.scale() <= kMaxBoneLengthM)) {
        return core::Error(
            core::ErrorKind::kInput, largest.loc,
            fmt::format("{} is {:g} m once scaled, which is too large (expected "
                        "at most {:g} m; check :units length or the scale)",
                        largest.what, largest.size * skeleton.scale(), kMaxBoneLengthM));
    }
    const int n = skeleton.num_bones();
    if (static_cast<int>(motion.layout.offsets.size()) != n ||
        motion.values.size() !=
            static_cast<std::size_t>(motion.num_frames) * motion.layout.channels_per_frame) {
        return core::Error(core::ErrorKind::kInternal,
                           "motion channel layout does not match the skeleton");
    }
    for (int b = 0; b < n; ++b) {
        const BoneInfo& info = skeleton.bone(b);
        const int next = info.file_index + 1 < n ? motion.layout.offsets[info.file_index + 1]
                                                 : motion.layout.channels_per_frame;
        if (next - motion.layout.offsets[info.file_index] != static_cast<int>(info.dofs.size())) {
            return core::Error(
                core::ErrorKind::kInternal,
                fmt::format("motion layout gives bone '{}' a wrong channel count", info.name));
        }
    }

    Clip clip;
    clip.num_frames_ = motion.num_frames;
    clip.num_bones_ = n;
    clip.fps_ = fps;
    const auto translating = skeleton.translating_bones();
    const auto lengthening = skeleton.lengthening_bones();
    clip.num_translating_ = static_cast<int>(translating.size());
    clip.num_lengthening_ = static_cast<int>(lengthening.size());
    const std::size_t frames = static_cast<std::size_t>(motion.num_frames);
    clip.rotations_.resize(frames * n);
    clip.translations_.assign(frames * clip.num_translating_, math::Vec3::Zero());
    clip.length_deltas_.assign(frames * clip.num_lengthening_, 0.0);

    // Per bone: its translation and length slots (or -1).
    std::vector<int> translation_slot(n, -1);
    std::vector<int> length_slot(n, -1);
    for (int i = 0; i < clip.num_translating_; ++i) translation_slot[translating[i]] = i;
    for (int i = 0; i < clip.num_lengthening_; ++i) length_slot[lengthening[i]] = i;

    const double angle_scale = motion.angles_in_degrees ? math::kPi / 180.0 : 1.0;
    const double length_scale = skeleton.scale();
    for (std::size_t f = 0; f < frames; ++f) {
        const auto row = motion.frame(static_cast<int>(f));
        math::Quat* rot = clip.rotations_.data() + f * n;
        math::Vec3* tr = clip.translations_.data() + f * clip.num_translating_;
        double* dl = clip.length_deltas_.data() + f * clip.num_lengthening_;
        for (int b = 0; b < n; ++b) {
            const BoneInfo& info = skeleton.bone(b);
            const double* values = row.data() + motion.layout.offsets[info.file_index];
            math::Vec3 angles = math::Vec3::Zero();
            math::Vec3 translation = math::Vec3::Zero();
            double length_delta = 0.0;
            for (std::size_t c = 0; c < info.dofs.size(); ++c) {
                const Channel ch = info.dofs[c];
                if (IsRotation(ch)) {
                    angles[AxisOf(ch)] = values[c] * angle_scale;
                } else if (IsTranslation(ch)) {
                    translation[AxisOf(ch)] = values[c] * length_scale;
                } else {
                    length_delta = values[c] * length_scale;
                }
            }
            rot[b] = math::EulerToQuaternion(angles, info.order);
            if (translation_slot[b] >= 0) tr[translation_slot[b]] = translation;
            if (length_slot[b] >= 0) dl[length_slot[b]] = length_delta;
        }
    }
    return clip;
}

}  // namespace mocap::anim
