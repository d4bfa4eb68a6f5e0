// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Finding the hands, feet and head of a skeleton by bone name, across the naming schemes of the
// common exporters: CMU/VICON and HDM05 (`rhand`, `rfingers`, `rfoot`), endorphin
// (`RightWristJoint`, `RightFingersJoint`), Mixamo (`mixamorig:RightHand`), BVH conversions
// (`RightHand`, `RightFingerBase`, `RightWrist`, `RightToeBase`) and suffix styles (`hand_r`,
// `Hand.R`). Matching is case-insensitive on the name with any `prefix:` dropped and `_`, `-`,
// `.` and spaces removed; within a part, the first pattern that names a bone wins (the patterns
// go from the fingers' end of the hand, where a ball is held, to the wrist). Connector bones of
// BVH files (`PARENT>CHILD`, see bvh/bvh_parser.h) are never a part.
#pragma once

#include <string>
#include <string_view>

#include "anim/skeleton.h"

namespace mocap::anim {

enum class BodyPart { kRightHand, kLeftHand, kRightFoot, kLeftFoot, kHead };
inline constexpr BodyPart kBodyParts[] = {BodyPart::kRightHand, BodyPart::kLeftHand,
                                          BodyPart::kRightFoot, BodyPart::kLeftFoot,
                                          BodyPart::kHead};

// "right hand", "left foot", "head".
std::string_view ToString(BodyPart part);

// The bone index of `part` in `skeleton`, or -1 when no bone's name matches.
int FindBodyPart(const Skeleton& skeleton, BodyPart part);

// True when `name` matches one of `part`'s patterns (whatever other bones are called).
bool IsBodyPartName(std::string_view name, BodyPart part);

// `name` as matched: lower case, any `prefix:` dropped, `_ - .` and spaces removed.
std::string NormalizedBoneName(std::string_view name);

}  // namespace mocap::anim
