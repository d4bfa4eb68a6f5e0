// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// What each bone of a skeleton is, for drawing it as a mannequin: its class (torso, neck, upper
// arm, shin, ...) and its side. Found from the skeleton's structure, anchored on the hands, feet
// and head that anim/body_parts.h finds by name, so that the same rules serve CMU/VICON ASF,
// BVH conversions (whose bones are named after the joint they start at) and other exporters:
//  - the spine is the path from the head bone (anim/body_parts.h's head; without one, the
//    highest bone of the rest pose that holds no hand) down to the root; the head bone is kHead,
//    the bones above the highest point an arm leaves the spine are kNeck, the rest kTorso;
//  - a limb is the path from a hand or foot up to where it leaves the spine (or the root).
//    Walking up from the hand or foot, the first bone at least kLimbFraction of the path's
//    longest bone is the lower limb (forearm, shin), the next such bone the upper limb (upper
//    arm, thigh); bones below the lower limb are the hand or foot (the one next to it) and the
//    fingers or toes (beyond), bones above the upper limb the connectors (shoulder, pelvis).
//    Where the other side's limb has as many bones, both are read by their mean lengths (a
//    recording's arms may differ by a bone's length);
//  - a bone on no path takes the fingers' or toes' class and side when its parent is a hand,
//    foot, finger or toe (a thumb), else it is kOther and central.
// A limb's side is the side of the part it was found from (the names say which hand is left).
#pragma once

#include <vector>

#include "anim/skeleton.h"

namespace mocap::anim {

enum class BoneClass {
    kOther,
    kTorso,
    kNeck,
    kHead,
    kShoulder,  // from the spine to the upper arm (clavicle, collar)
    kUpperArm,
    kForearm,
    kHand,
    kFinger,
    kPelvis,  // from the root to the thigh (hip joint)
    kThigh,
    kShin,
    kFoot,
    kToe,
};

enum class BodySide { kCentre, kLeft, kRight };

struct BoneRole {
    BoneClass bone_class = BoneClass::kOther;
    BodySide side = BodySide::kCentre;
};

// A lower or upper limb is at least this fraction of its limb path's longest bone.
inline constexpr double kLimbFraction = 0.55;

// One role per bone (index 0, the root, is kOther and central).
std::vector<BoneRole> ClassifyBones(const Skeleton& skeleton);

}  // namespace mocap::anim
