// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/bone_roles.h"

#include <algorithm>

#include "anim/body_parts.h"
#include "anim/forward_kinematics.h"

namespace mocap::anim {
namespace {

// The bones from `bone` up to (not including) the first one `stop` says is the end, nearest
// first; the root (index 0) always ends it.
template <typename Stop>
std::vector<int> PathUp(const Skeleton& skeleton, int bone, Stop stop) {
    std::vector<int> path;
    for (int b = bone; b > 0 && !stop(b); b = skeleton.parents()[b]) path.push_back(b);
    return path;
}

struct LimbClasses {
    BoneClass extremity, tip, lower, upper, connector;
};

// Classifies one limb's path (from the hand or foot up), as the header describes, by the
// bones' lengths `lengths` (one per path bone).
void ClassifyLimb(const std::vector<int>& path, const std::vector<double>& lengths,
                  const LimbClasses& c, BodySide side, std::vector<BoneRole>* roles) {
    const double longest = *std::max_element(lengths.begin(), lengths.end());
    int found = 0;  // limb segments found so far, walking up
    std::vector<int> extremities;
    for (std::size_t i = 0; i < path.size(); ++i) {
        BoneClass cls = c.connector;
        if (found < 2 && lengths[i] >= kLimbFraction * longest) {
            cls = found++ == 0 ? c.lower : c.upper;
        } else if (found == 0) {
            extremities.push_back(path[i]);
            continue;
        }
        (*roles)[path[i]] = {cls, side};
    }
    // The extremity bone nearest the lower limb is the hand or foot; any beyond it the tips.
    for (std::size_t i = 0; i < extremities.size(); ++i) {
        const bool nearest = i + 1 == extremities.size();
        (*roles)[extremities[i]] = {nearest ? c.extremity : c.tip, side};
    }
}

std::vector<double> LengthsOf(const Skeleton& skeleton, const std::vector<int>& path) {
    std::vector<double> lengths;
    for (const int b : path) lengths.push_back(skeleton.bone(b).length);
    return lengths;
}

// The head found by name; else the highest bone in the rest pose that holds no hand (neither
// is one nor has one below it): the top of the neck, where a skeleton names no head.
int HeadBone(const Skeleton& skeleton) {
    if (const int head = FindBodyPart(skeleton, BodyPart::kHead); head > 0) return head;
    std::vector<bool> holds_hand(static_cast<std::size_t>(skeleton.num_bones()), false);
    for (const BodyPart hand : {BodyPart::kLeftHand, BodyPart::kRightHand}) {
        for (int b = FindBodyPart(skeleton, hand); b > 0; b = skeleton.parents()[b]) {
            holds_hand[b] = true;
        }
    }
    const WorldPose rest = RestPose(skeleton);
    int best = -1;
    for (int b = 1; b < skeleton.num_bones(); ++b) {
        if (holds_hand[b] || skeleton.bone(b).length <= 0) continue;
        if (best < 0 || rest.positions[b].y() > rest.positions[best].y()) best = b;
    }
    return best;
}

bool IsExtremity(BoneClass c) {
    return c == BoneClass::kHand || c == BoneClass::kFinger || c == BoneClass::kFoot ||
           c == BoneClass::kToe;
}

}  // namespace

std::vector<BoneRole> ClassifyBones(const Skeleton& skeleton) {
    const int n = skeleton.num_bones();
    std::vector<BoneRole> roles(static_cast<std::size_t>(n));
    std::vector<bool> spine(static_cast<std::size_t>(n), false);
    const int head = HeadBone(skeleton);
    const std::vector<int> spine_path =
        head > 0 ? PathUp(skeleton, head, [](int) { return false; }) : std::vector<int>{};
    for (const int b : spine_path) spine[b] = true;
    const auto on_spine = [&](int b) { return spine[b]; };

    // The limbs; where the arms leave the spine bounds the neck.
    std::size_t neck_end = 0;  // spine_path[0, neck_end) are the head and neck
    struct Limb {
        BodyPart part;
        BodySide side;
        bool arm;
    };
    constexpr Limb kLimbs[] = {{BodyPart::kLeftHand, BodySide::kLeft, true},
                               {BodyPart::kRightHand, BodySide::kRight, true},
                               {BodyPart::kLeftFoot, BodySide::kLeft, false},
                               {BodyPart::kRightFoot, BodySide::kRight, false}};
    constexpr LimbClasses kArm{BoneClass::kHand, BoneClass::kFinger, BoneClass::kForearm,
                               BoneClass::kUpperArm, BoneClass::kShoulder};
    constexpr LimbClasses kLeg{BoneClass::kFoot, BoneClass::kToe, BoneClass::kShin,
                               BoneClass::kThigh, BoneClass::kPelvis};
    std::vector<int> paths[4];
    for (int i = 0; i < 4; ++i) {
        const int end = FindBodyPart(skeleton, kLimbs[i].part);
        if (end > 0 && !spine[end]) paths[i] = PathUp(skeleton, end, on_spine);
    }
    for (int i = 0; i < 4; ++i) {
        const Limb& limb = kLimbs[i];
        const std::vector<int>& path = paths[i];
        if (path.empty()) continue;
        // A limb of the same shape on the other side: both are read by their mean lengths, so
        // a recording's asymmetry does not make the two sides' bones differ.
        const std::vector<int>& other = paths[i ^ 1];
        std::vector<double> lengths = LengthsOf(skeleton, path);
        if (other.size() == path.size()) {
            const std::vector<double> mirrored = LengthsOf(skeleton, other);
            for (std::size_t k = 0; k < lengths.size(); ++k) {
                lengths[k] = 0.5 * (lengths[k] + mirrored[k]);
            }
        }
        ClassifyLimb(path, lengths, limb.arm ? kArm : kLeg, limb.side, &roles);
        if (!limb.arm) continue;
        const int branch = skeleton.parents()[path.back()];
        const auto at = std::find(spine_path.begin(), spine_path.end(), branch);
        if (at != spine_path.end()) {
            neck_end = std::max(neck_end, static_cast<std::size_t>(at - spine_path.begin()));
        }
    }
    // Without arms on the spine, the bone below the head is the neck.
    if (neck_end == 0) neck_end = std::min<std::size_t>(2, spine_path.size());
    for (std::size_t i = 0; i < spine_path.size(); ++i) {
        const BoneClass cls = i == 0         ? BoneClass::kHead
                              : i < neck_end ? BoneClass::kNeck
                                             : BoneClass::kTorso;
        roles[spine_path[i]] = {cls, BodySide::kCentre};
    }

    // The rest: thumbs and the like take their parent's extremity and side; any other stays
    // kOther and central (a neck hanging from a collar bone is not the collar's side).
    for (int b = 1; b < n; ++b) {
        if (roles[b].bone_class != BoneClass::kOther || spine[b]) continue;
        const BoneRole parent = roles[skeleton.parents()[b]];
        if (!IsExtremity(parent.bone_class)) continue;
        const bool arm =
            parent.bone_class == BoneClass::kHand || parent.bone_class == BoneClass::kFinger;
        roles[b] = {arm ? BoneClass::kFinger : BoneClass::kToe, parent.side};
    }
    return roles;
}

}  // namespace mocap::anim
