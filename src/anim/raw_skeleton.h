// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// RawSkeleton: an editable, format-agnostic skeleton description, as a file declares it. Numbers
// are in the file's own units (lengths in file length units, angles in degrees or radians as
// `angles_in_degrees` says); SkeletonBuilder converts them to metres and radians once.
//
// The root is implicit (not in `bones`). Bones keep the file's order; `parent` indexes `bones`,
// or is kRootParent for a child of the root, or kUnresolvedParent if no hierarchy line names it.
// Each bone carries the FileLoc of its declaration and of its hierarchy entry so that Validate()
// can point at the line to fix.
#pragma once

#include <string>
#include <vector>

#include "anim/channel.h"
#include "core/error.h"
#include "core/expected.h"
#include "math/rotation.h"

namespace mocap::anim {

// Largest skeleton accepted (bones, root excluded); the CMU skeleton has 30.
inline constexpr int kMaxBones = 1024;

// Scales (metres per file length unit) accepted, given (--scale) or implied by `:units length L`
// (0.0254 / L): beyond them a length unit is a mistake, and lengths times it may overflow.
inline constexpr double kMinScale = 1e-9;
inline constexpr double kMaxScale = 1e9;

// A dof's limit in file units; either end may be infinite.
struct DofLimit {
    double lo = 0.0;
    double hi = 0.0;
};

struct RawBone {
    static constexpr int kRootParent = -1;
    static constexpr int kUnresolvedParent = -2;

    int id = 0;                     // the file's `id`; informational only
    std::string name;               // unique, case-sensitive
    math::Vec3 direction{0, 0, 0};  // rest direction in the world frame; normalised by the builder
    double length = 0.0;            // file length units, >= 0
    math::Vec3 axis{0, 0, 0};       // Euler angles of the bone's local frame C (file angle units)
    math::RotationOrder axis_order = math::RotationOrder::kXYZ;  // also the order of the motion
    std::vector<Channel> dofs;     // channels in the order an AMC line lists them
    std::vector<DofLimit> limits;  // empty, or one per dof
    int parent = kUnresolvedParent;
    core::FileLoc decl_loc;    // where the bone's block begins
    core::FileLoc parent_loc;  // where the hierarchy names it as a child
};

struct RawSkeleton {
    std::string version;  // `:version`, may be empty
    std::string name;     // `:name`, may be empty
    double mass_unit = 1.0;
    double length_unit = 1.0;  // `:units length L`: one file length unit is 1/L inch
    bool angles_in_degrees = true;
    std::vector<Channel> root_order;  // channel order of the root's motion values
    math::RotationOrder root_axis_order = math::RotationOrder::kXYZ;
    math::Vec3 root_position{0, 0, 0};     // file length units
    math::Vec3 root_orientation{0, 0, 0};  // file angle units, in root_axis_order
    std::vector<RawBone> bones;
    core::FileLoc root_loc;  // where `:root` appears (or the file, line 0)

    // Metres per file length unit implied by `:units length L`: one unit is 1/L inch, so
    // 0.0254 / L (CMU files say length 0.45).
    double DefaultScale() const { return 0.0254 / length_unit; }

    // Checks the invariants the builder relies on; the first failure is returned, located at the
    // offending declaration:
    //  - at least one bone; at most kMaxBones bones;
    //  - names non-empty, unique and not "root";
    //  - length finite and >= 0; direction finite and non-zero when length > 0 (its size may
    //    overflow a double: only its direction counts);
    //  - limits empty or one per dof; no channel twice in one dof list;
    //  - every bone has a parent, and following parents reaches the root (no cycles);
    //  - root_order has no channel twice and no length channel.
    core::Expected<void> Validate() const;
};

}  // namespace mocap::anim
