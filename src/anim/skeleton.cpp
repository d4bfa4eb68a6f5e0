// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/skeleton.h"

#include <fmt/format.h>

#include <cmath>

namespace mocap::anim {
namespace {

double AngleToRadians(double value, bool degrees) {
    return degrees ? math::DegToRad(value) : value;
}

// Converts a file's limit to radians (rotation dofs) or metres (translation and length dofs).
DofLimit ConvertLimit(const DofLimit& limit, Channel channel, bool degrees, double scale) {
    if (IsRotation(channel)) {
        return {AngleToRadians(limit.lo, degrees), AngleToRadians(limit.hi, degrees)};
    }
    return {limit.lo * scale, limit.hi * scale};
}

}  // namespace

int Skeleton::Find(std::string_view name) const {
    for (int b = 0; b < num_bones(); ++b) {
        if (bones_[b].name == name) return b;
    }
    return -1;
}

core::Expected<Skeleton> BuildSkeleton(const RawSkeleton& raw, double scale) {
    if (!std::isfinite(scale) || scale <= 0) {
        return core::Error(
            core::ErrorKind::kUsage,
            fmt::format("scale {} is invalid (expected a finite number > 0)", scale));
    }
    MOCAP_TRY(raw.Validate());

    const bool degrees = raw.angles_in_degrees;
    const int n = static_cast<int>(raw.bones.size());

    // Children lists in file order (index n stands for the root), then an explicit-stack DFS.
    std::vector<std::vector<int>> children(n + 1);
    for (int i = 0; i < n; ++i) {
        const int parent = raw.bones[i].parent == RawBone::kRootParent ? n : raw.bones[i].parent;
        children[parent].push_back(i);
    }
    std::vector<int> dfs_raw;  // raw bone index per DFS position (root excluded)
    std::vector<int> dfs_parent_raw;
    dfs_raw.reserve(n);
    struct Item {
        int raw;
        int parent_raw;
    };
    std::vector<Item> stack;
    for (auto it = children[n].rbegin(); it != children[n].rend(); ++it) stack.push_back({*it, n});
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        dfs_raw.push_back(item.raw);
        dfs_parent_raw.push_back(item.parent_raw);
        for (auto it = children[item.raw].rbegin(); it != children[item.raw].rend(); ++it) {
            stack.push_back({*it, item.raw});
        }
    }
    CHECK_EQ(static_cast<int>(dfs_raw.size()), n);  // Validate() guarantees a tree

    Skeleton s;
    s.scale_ = scale;
    s.name_ = raw.name;
    s.root_position_ = raw.root_position * scale;
    if (!(s.root_position_.cwiseAbs().maxCoeff() <= kMaxBoneLengthM)) {
        return core::Error(core::ErrorKind::kInput, raw.root_loc,
                           fmt::format("the root position is too large (expected at most {:g} m "
                                       "from the origin; check :units length or the scale)",
                                       kMaxBoneLengthM));
    }
    const int num_bones = n + 1;
    s.parents_.resize(num_bones);
    s.frame_offsets_.resize(num_bones);
    s.local_offsets_.resize(num_bones);
    s.bones_.resize(num_bones);
    s.from_file_index_.resize(num_bones);
    s.rotation_axes_.resize(num_bones);
    auto axes_of = [](const std::vector<Channel>& dofs) {
        std::uint8_t mask = 0;
        for (Channel c : dofs) {
            if (IsRotation(c)) mask = static_cast<std::uint8_t>(mask | (1u << AxisOf(c)));
        }
        return mask;
    };

    // Root.
    BoneInfo& root = s.bones_[0];
    root.name = "root";
    root.dofs = raw.root_order;
    root.order = raw.root_axis_order;
    const math::Vec3 root_orientation =
        degrees ? math::Vec3(raw.root_orientation * (math::kPi / 180.0)) : raw.root_orientation;
    root.axis = math::EulerToQuaternion(root_orientation, raw.root_axis_order);
    root.file_index = 0;
    s.parents_[0] = Skeleton::kNoParent;
    s.frame_offsets_[0] = root.axis;
    s.local_offsets_[0] = math::Vec3::Zero();
    s.from_file_index_[0] = 0;
    s.translating_bones_.push_back(0);
    s.rotation_axes_[0] = axes_of(root.dofs);

    std::vector<int> bone_of_raw(n + 1);
    bone_of_raw[n] = 0;
    for (int k = 0; k < n; ++k) bone_of_raw[dfs_raw[k]] = k + 1;

    for (int k = 0; k < n; ++k) {
        const int b = k + 1;
        const RawBone& rb = raw.bones[dfs_raw[k]];
        BoneInfo& info = s.bones_[b];
        info.name = rb.name;
        info.dofs = rb.dofs;
        for (std::size_t c = 0; c < rb.limits.size(); ++c) {
            info.limits.push_back(ConvertLimit(rb.limits[c], rb.dofs[c], degrees, scale));
        }
        info.order = rb.axis_order;
        const math::Vec3 axis_angles =
            degrees ? math::Vec3(rb.axis * (math::kPi / 180.0)) : rb.axis;
        info.axis = math::EulerToQuaternion(axis_angles, rb.axis_order);
        info.length = rb.length * scale;
        if (!(info.length <= kMaxBoneLengthM)) {
            return core::Error(core::ErrorKind::kInput, rb.decl_loc,
                               fmt::format("bone '{}' is {:g} m long, which is too large (expected "
                                           "at most {:g} m; check :units length or the scale)",
                                           rb.name, info.length, kMaxBoneLengthM));
        }
        info.direction = rb.length > 0 || rb.direction.norm() > 1e-12 ? rb.direction.normalized()
                                                                      : math::Vec3::Zero();
        info.file_index = dfs_raw[k] + 1;

        const int parent = bone_of_raw[dfs_parent_raw[k]];
        s.parents_[b] = static_cast<std::int16_t>(parent);
        s.frame_offsets_[b] = (s.bones_[parent].axis.conjugate() * info.axis).normalized();
        s.local_offsets_[b] = info.axis.conjugate() * (info.direction * info.length);
        s.from_file_index_[info.file_index] = b;
        s.rotation_axes_[b] = axes_of(rb.dofs);

        bool translates = false;
        bool lengthens = false;
        for (Channel c : rb.dofs) {
            translates = translates || IsTranslation(c);
            lengthens = lengthens || c == Channel::kL;
        }
        if (translates) s.translating_bones_.push_back(static_cast<std::int16_t>(b));
        if (lengthens) s.lengthening_bones_.push_back(static_cast<std::int16_t>(b));
    }
    return s;
}

}  // namespace mocap::anim
