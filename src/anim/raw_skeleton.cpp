// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/raw_skeleton.h"

#include <fmt/format.h>

#include <cmath>
#include <unordered_map>

namespace mocap::anim {
namespace {

core::Error At(const core::FileLoc& loc, std::string message) {
    return core::Error(core::ErrorKind::kInput, loc, std::move(message));
}

bool HasDuplicateChannel(const std::vector<Channel>& channels) {
    for (std::size_t i = 0; i < channels.size(); ++i)
        for (std::size_t j = i + 1; j < channels.size(); ++j)
            if (channels[i] == channels[j]) return true;
    return false;
}

}  // namespace

core::Expected<void> RawSkeleton::Validate() const {
    if (bones.empty()) return At(root_loc, "skeleton has no bones (expected a :bonedata section)");
    if (bones.size() > static_cast<std::size_t>(kMaxBones)) {
        return At(bones[kMaxBones].decl_loc,
                  fmt::format("too many bones (the limit is {})", kMaxBones));
    }
    if (HasDuplicateChannel(root_order)) {
        return At(root_loc,
                  "root order lists a channel twice (expected each of TX TY TZ RX RY RZ "
                  "at most once)");
    }
    for (Channel c : root_order) {
        if (c == Channel::kL) return At(root_loc, "root order cannot have a length channel 'l'");
    }
    std::unordered_map<std::string, int> by_name;
    for (std::size_t i = 0; i < bones.size(); ++i) {
        const RawBone& b = bones[i];
        if (b.name.empty()) return At(b.decl_loc, "bone has no name (expected 'name NAME')");
        if (b.name == "root") return At(b.decl_loc, "a bone cannot be named 'root'");
        if (!by_name.emplace(b.name, static_cast<int>(i)).second) {
            return At(b.decl_loc, fmt::format("duplicate bone '{}'", b.name));
        }
        if (!std::isfinite(b.length) || b.length < 0) {
            return At(b.decl_loc,
                      fmt::format("bone '{}' has length {} (expected a finite length >= 0)", b.name,
                                  b.length));
        }
        if (!b.direction.allFinite() || (b.length > 0 && b.direction.stableNorm() < 1e-12)) {
            return At(b.decl_loc,
                      fmt::format("bone '{}' has a zero or invalid direction (expected a non-zero "
                                  "vector)",
                                  b.name));
        }
        if (!b.axis.allFinite()) {
            return At(b.decl_loc, fmt::format("bone '{}' has a non-finite axis", b.name));
        }
        if (!b.limits.empty() && b.limits.size() != b.dofs.size()) {
            return At(b.decl_loc,
                      fmt::format("bone '{}' has {} limits for {} dofs (expected one (lo hi) pair "
                                  "per dof)",
                                  b.name, b.limits.size(), b.dofs.size()));
        }
        if (HasDuplicateChannel(b.dofs)) {
            return At(b.decl_loc, fmt::format("bone '{}' lists a dof twice", b.name));
        }
    }
    // Every bone must reach the root by following parents; walking at most bones.size() steps
    // distinguishes a chain to the root from a cycle.
    for (std::size_t i = 0; i < bones.size(); ++i) {
        const RawBone& b = bones[i];
        if (b.parent == RawBone::kUnresolvedParent) {
            return At(b.decl_loc,
                      fmt::format("bone '{}' has no parent (expected it as a child in :hierarchy)",
                                  b.name));
        }
        int current = static_cast<int>(i);
        std::size_t steps = 0;
        while (current != RawBone::kRootParent) {
            const int parent = bones[current].parent;
            if (parent == RawBone::kUnresolvedParent || ++steps > bones.size()) {
                return At(b.parent_loc,
                          fmt::format("bone '{}' is not connected to the root: the hierarchy has a "
                                      "cycle (expected a tree rooted at 'root')",
                                      b.name));
            }
            if (parent != RawBone::kRootParent &&
                (parent < 0 || parent >= static_cast<int>(bones.size()))) {
                return At(b.parent_loc, fmt::format("bone '{}' has an invalid parent", b.name));
            }
            current = parent;
        }
    }
    return {};
}

}  // namespace mocap::anim
