// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ASF writer: anim::RawSkeleton -> Acclaim Skeleton File text, the inverse of ParseAsf, in the
// layout of the CMU database's files (`:version 1.10`, `:units` with a numeric length unit,
// `:root`, `:bonedata` blocks, `:hierarchy`), so that CMU tools read it as they read CMU data.
// Numbers print in their shortest round-trip form, so reading the text back gives the same
// skeleton. A bone of length 0 with no direction is written pointing +y (any direction gives the
// same joints; other readers normalise it). Names must be single tokens (WithAsfNames).
#pragma once

#include <optional>
#include <string>

#include "anim/raw_skeleton.h"
#include "core/expected.h"

namespace mocap::acclaim {

// `skeleton` with names an ASF (and its AMC) can hold: a space, tab or `#` in a name (a BVH's
// `Bip01 R Hand`) becomes `_`. Fails (kInput, at the bone, naming both) when that makes two
// names equal, or a bone's name `root`.
core::Expected<anim::RawSkeleton> WithAsfNames(anim::RawSkeleton skeleton);

// `skeleton` with each bone's rotation dofs (and their limits), and the root's rotation channels,
// listed in the order its `axis` applies them (axis ZXY: rz rx ry), where a BVH lists its
// channels in the reverse (Yrotation Xrotation Zrotation). This library turns a bone in its axis
// order whatever the dof order; readers that turn it in dof order then agree, as on CMU's files,
// where the two orders are the same. The translation and length dofs keep their places.
anim::RawSkeleton WithDofsInAxisOrder(anim::RawSkeleton skeleton);

// The ASF text of `skeleton`, whose names are single tokens (WithAsfNames). `metres_per_unit`,
// when given, is declared instead of the skeleton's own unit (`:units length 0.0254 /
// metres_per_unit`), for a skeleton scaled on load. `documentation` lines go in a
// `:documentation` section.
std::string WriteAsf(const anim::RawSkeleton& skeleton, std::optional<double> metres_per_unit,
                     const std::string& documentation);

}  // namespace mocap::acclaim
