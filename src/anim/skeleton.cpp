// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/skeleton.h"

#include <fmt/format.h>

#include <cmath>

namespace mocap::anim {
namespace {

double AngleToRadians(double value, bool degrees) {
    return degrees ? math::DegToRad(value) : value;
}

// Euler angles (degrees when `degrees`, else radians) in radians.
math::Vec3 AnglesToRadians(const math::Vec3& angles, bool degrees) {
    return degrees ? math::Vec3(angles * (math::kPi / 180.0)) : angles;
}

// Converts a file's limit to radians (rotation dofs) or metres (translation and length dofs).
DofLimit ConvertLimit(const DofLimit& limit, Channel channel, bool degrees, double scale) {
    if (IsRotation(channel)) {
        return {AngleToRadians(limit.lo, degrees), AngleToRadians(limit.hi, degrees)};
    }
    return {limit.lo * scale, limit.hi * scale};
}

// Bit a (0, 1, 2 for X, Y, Z) set for each r<axis> channel in `dofs`.
std::uint8_t RotationAxesOf(const std::vector<Channel>& dofs) {
    std::uint8_t mask = 0;
    for (Channel c : dofs) {
        if (IsRotation(c)) mask = static_cast<std::uint8_t>(mask | (1u << AxisOf(c)));
    }
    return mask;
}

// The raw bones in depth-first order, children in file order. With n = raw.bones.size(), index
// n stands for the root: bone k + 1 of the Skeleton is raw bone raw[k], whose parent is raw bone
// parent_raw[k] (n for the root). Needs a tree (RawSkeleton::Validate); both have n entries.
struct DepthFirstOrder {
    std::vector<int> raw;
    std::vector<int> parent_raw;
};

DepthFirstOrder OrderDepthFirst(const RawSkeleton& raw) {
    const int n = static_cast<int>(raw.bones.size());
    // Children lists in file order (index n stands for the root), then an explicit-stack DFS.
    std::vector<std::vector<int>> children(n + 1);
    for (int i = 0; i < n; ++i) {
        const int parent = raw.bones[i].parent == RawBone::kRootParent ? n : raw.bones[i].parent;
        children[parent].push_back(i);
    }
    DepthFirstOrder order;
    order.raw.reserve(n);
    struct Item {
        int raw;
        int parent_raw;
    };
    std::vector<Item> stack;
    for (auto it = children[n].rbegin(); it != children[n].rend(); ++it) stack.push_back({*it, n});
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        order.raw.push_back(item.raw);
        order.parent_raw.push_back(item.parent_raw);
        for (auto it = children[item.raw].rbegin(); it != children[item.raw].rend(); ++it) {
            stack.push_back({*it, item.raw});
        }
    }
    CHECK_EQ(static_cast<int>(order.raw.size()), n);  // Validate() guarantees a tree
    return order;
}

// The root position in metres (file lengths times `scale`). Fails (kInput, at the root) when a
// coordinate is farther than kMaxBoneLengthM from the origin.
core::Expected<math::Vec3> ScaledRootPosition(const RawSkeleton& raw, double scale) {
    const math::Vec3 position = raw.root_position * scale;
    if (!(position.cwiseAbs().maxCoeff() <= kMaxBoneLengthM)) {
        return core::Error(core::ErrorKind::kInput, raw.root_loc,
                           fmt::format("the root position is too large (expected at most {:g} m "
                                       "from the origin; check :units length or the scale)",
                                       kMaxBoneLengthM));
    }
    return position;
}

// Bone 0's description: named "root", the :root order's dofs and axis order, its rest frame
// from the :root orientation; no limits, direction or length.
BoneInfo RootInfo(const RawSkeleton& raw) {
    BoneInfo root;
    root.name = "root";
    root.dofs = raw.root_order;
    root.order = raw.root_axis_order;
    const math::Vec3 root_orientation =
        AnglesToRadians(raw.root_orientation, raw.angles_in_degrees);
    root.axis = math::EulerToQuaternion(root_orientation, raw.root_axis_order);
    root.file_index = 0;
    return root;
}

// The description of raw bone `raw_index` (`rb`), in radians and metres (`scale`: metres per
// file length unit). Fails (kInput, at the bone's declaration) when its scaled length is over
// kMaxBoneLengthM or not a number.
core::Expected<BoneInfo> BoneInfoOf(const RawBone& rb, int raw_index, bool degrees, double scale) {
    BoneInfo info;
    info.name = rb.name;
    info.dofs = rb.dofs;
    for (std::size_t c = 0; c < rb.limits.size(); ++c) {
        info.limits.push_back(ConvertLimit(rb.limits[c], rb.dofs[c], degrees, scale));
    }
    info.order = rb.axis_order;
    info.axis = math::EulerToQuaternion(AnglesToRadians(rb.axis, degrees), rb.axis_order);
    info.length = rb.length * scale;
    if (!(info.length <= kMaxBoneLengthM)) {
        return core::Error(core::ErrorKind::kInput, rb.decl_loc,
                           fmt::format("bone '{}' is {:g} m long, which is too large (expected "
                                       "at most {:g} m; check :units length or the scale)",
                                       rb.name, info.length, kMaxBoneLengthM));
    }
    // Divided by its largest coordinate first: a direction such as (1e200, 1e200, 0) has a
    // size that overflows, which would make it (and the bone) zero.
    const double largest = rb.direction.cwiseAbs().maxCoeff();
    info.direction = largest > 0 && (rb.length > 0 || rb.direction.stableNorm() > 1e-12)
                         ? math::Vec3(rb.direction / largest).normalized()
                         : math::Vec3::Zero();
    info.file_index = raw_index + 1;
    return info;
}

bool HasTranslation(const std::vector<Channel>& dofs) {
    bool translates = false;
    for (Channel c : dofs) translates = translates || IsTranslation(c);
    return translates;
}

bool HasLength(const std::vector<Channel>& dofs) {
    bool lengthens = false;
    for (Channel c : dofs) lengthens = lengthens || c == Channel::kL;
    return lengthens;
}

}  // namespace

int Skeleton::Find(std::string_view name) const {
    for (int b = 0; b < num_bones(); ++b) {
        if (bones_[b].name == name) return b;
    }
    return -1;
}

// Steps: check the scale and the raw skeleton, order the bones depth first, then fill bone 0
// (the root) and each bone b = k + 1 in that order, so that a parent's axis is set before its
// children's offsets are computed from it. Checks run in this order: scale, Validate(), root
// position, then each bone's length in depth-first order.
core::Expected<Skeleton> BuildSkeleton(const RawSkeleton& raw, double scale) {
    if (!(scale >= kMinScale && scale <= kMaxScale)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("scale {} is invalid (expected {:g} to {:g} metres per file "
                                       "length unit)",
                                       scale, kMinScale, kMaxScale));
    }
    MOCAP_TRY(raw.Validate());

    const bool degrees = raw.angles_in_degrees;
    const int n = static_cast<int>(raw.bones.size());
    const DepthFirstOrder dfs = OrderDepthFirst(raw);

    Skeleton s;
    s.scale_ = scale;
    s.name_ = raw.name;
    MOCAP_ASSIGN_OR_RETURN(s.root_position_, ScaledRootPosition(raw, scale));
    const int num_bones = n + 1;
    s.parents_.resize(num_bones);
    s.frame_offsets_.resize(num_bones);
    s.local_offsets_.resize(num_bones);
    s.bones_.resize(num_bones);
    s.from_file_index_.resize(num_bones);
    s.rotation_axes_.resize(num_bones);

    // Root.
    s.bones_[0] = RootInfo(raw);
    s.parents_[0] = Skeleton::kNoParent;
    s.frame_offsets_[0] = s.bones_[0].axis;
    s.local_offsets_[0] = math::Vec3::Zero();
    s.from_file_index_[0] = 0;
    s.translating_bones_.push_back(0);
    s.rotation_axes_[0] = RotationAxesOf(s.bones_[0].dofs);

    // Skeleton bone index of each raw bone (n: the root).
    std::vector<int> bone_of_raw(n + 1);
    bone_of_raw[n] = 0;
    for (int k = 0; k < n; ++k) bone_of_raw[dfs.raw[k]] = k + 1;

    for (int k = 0; k < n; ++k) {
        const int b = k + 1;
        const RawBone& rb = raw.bones[dfs.raw[k]];
        MOCAP_ASSIGN_OR_RETURN(s.bones_[b], BoneInfoOf(rb, dfs.raw[k], degrees, scale));
        const BoneInfo& info = s.bones_[b];
        const int parent = bone_of_raw[dfs.parent_raw[k]];  // < b: DFS order
        s.parents_[b] = static_cast<std::int16_t>(parent);
        s.frame_offsets_[b] = (s.bones_[parent].axis.conjugate() * info.axis).normalized();
        s.local_offsets_[b] = info.axis.conjugate() * (info.direction * info.length);
        s.from_file_index_[info.file_index] = b;
        s.rotation_axes_[b] = RotationAxesOf(rb.dofs);
        if (HasTranslation(rb.dofs)) s.translating_bones_.push_back(static_cast<std::int16_t>(b));
        if (HasLength(rb.dofs)) s.lengthening_bones_.push_back(static_cast<std::int16_t>(b));
    }
    return s;
}

}  // namespace mocap::anim
