// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Skeleton: the immutable runtime skeleton, built once from a RawSkeleton by BuildSkeleton().
// World units are metres, angles radians.
//
// Bones are in depth-first order with the root at index 0, so every parent precedes its children
// and forward kinematics is one forward loop over `parents()`. Per bone b with parent p it stores
// the hot data FK needs, precomputed from the file's rest frame C_b (the ASF `axis`):
//   frame_offsets[b] = C_p^-1 * C_b       (root: C_root)
//   local_offsets[b] = C_b^-1 * direction_b * length_b   (metres, in b's axis frame)
// so that with H_b = G_b * C_b (the world orientation of b's axis frame),
//   H_b = H_p * frame_offsets[b] * M_b  and  end_b = end_p + H_b * local_offsets[b],
// which is exactly G_b = G_p * C_b * M_b * C_b^-1, end_b = start_b + G_b * direction_b * length_b.
// Cold, descriptive data (names, dofs, limits) lives in BoneInfo. Copyable value; cheap to move.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "anim/raw_skeleton.h"

namespace mocap::anim {

struct BoneInfo {
    std::string name;              // "root" for bone 0
    std::vector<Channel> dofs;     // channel order in the motion file
    std::vector<DofLimit> limits;  // radians or metres; empty when the file gives none
    math::RotationOrder order = math::RotationOrder::kXYZ;  // of `axis` and of the motion
    math::Quat axis = math::Quat::Identity();  // C_b: the bone's rest frame in the world
    math::Vec3 direction{0, 0, 0};  // unit rest direction in the world (zero for the root)
    double length = 0.0;            // metres
    int file_index = 0;             // 0 for the root, i + 1 for RawSkeleton bone i
};

class Skeleton {
  public:
    static constexpr std::int16_t kNoParent = -1;

    int num_bones() const { return static_cast<int>(parents_.size()); }  // root included
    std::span<const std::int16_t> parents() const { return parents_; }
    std::span<const math::Quat> frame_offsets() const { return frame_offsets_; }
    std::span<const math::Vec3> local_offsets() const { return local_offsets_; }
    const BoneInfo& bone(int b) const { return bones_[b]; }

    // Per bone, which rotation axes its motion may turn about: bit a (a = 0, 1, 2 for X, Y, Z) is
    // set when the bone has an r<axis> dof. Sampling keeps each rotation within this set.
    std::span<const std::uint8_t> rotation_axes() const { return rotation_axes_; }

    // Bones whose motion carries a translation (tx/ty/tz), root first, and bones with a length
    // channel (l); each in increasing bone index. The root is always a translating bone.
    std::span<const std::int16_t> translating_bones() const { return translating_bones_; }
    std::span<const std::int16_t> lengthening_bones() const { return lengthening_bones_; }

    // The bone with this exact name, or -1.
    int Find(std::string_view name) const;
    // The bone declared at file position `file_index` (0 = root).
    int FromFileIndex(int file_index) const { return from_file_index_[file_index]; }

    const math::Vec3& root_position() const { return root_position_; }  // metres
    double scale() const { return scale_; }            // metres per file length unit
    const std::string& name() const { return name_; }  // the file's `:name`

  private:
    friend core::Expected<Skeleton> BuildSkeleton(const RawSkeleton& raw, double scale);
    Skeleton() = default;

    std::vector<std::int16_t> parents_;
    std::vector<math::Quat> frame_offsets_;
    std::vector<math::Vec3> local_offsets_;
    std::vector<BoneInfo> bones_;
    std::vector<std::uint8_t> rotation_axes_;
    std::vector<std::int16_t> translating_bones_;
    std::vector<std::int16_t> lengthening_bones_;
    std::vector<int> from_file_index_;
    math::Vec3 root_position_{0, 0, 0};
    double scale_ = 1.0;
    std::string name_;
};

// Longest bone, and farthest root position from the origin, accepted in world units (metres):
// beyond it a skeleton is a units mistake, and its sums would overflow.
inline constexpr double kMaxBoneLengthM = 1e6;

// Validates `raw` (RawSkeleton::Validate) and builds the runtime skeleton. `scale` is metres (world
// units) per file length unit, usually raw.DefaultScale(); it must be in kMinScale..kMaxScale
// (kUsage). Fails (kInput, at the bone or the root) for a bone longer than kMaxBoneLengthM, or a
// root position coordinate larger than it, once scaled.
core::Expected<Skeleton> BuildSkeleton(const RawSkeleton& raw, double scale);

}  // namespace mocap::anim
