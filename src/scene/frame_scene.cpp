// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/frame_scene.h"

#include <algorithm>

#include "anim/forward_kinematics.h"

namespace mocap::scene {

using anim::BoneClass;

double SkeletonSize(const anim::Skeleton& skeleton) {
    const anim::WorldPose rest = anim::RestPose(skeleton);
    math::Vec3 lo = rest.positions[0], hi = lo;
    for (const math::Vec3& p : rest.positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    return (hi - lo).maxCoeff();
}

namespace {

// Bones shorter than this (metres) are points: connectors of zero length, end markers.
constexpr double kMinBoneLengthM = 1e-4;

// The torso's radius at the waist and at the chest, as fractions of the skeleton's size.
constexpr double kWaistFraction = 0.050, kChestFraction = 0.062;

// Gives the chains of drawn bones (each the parent of the next) that start with a bone of class
// `first` and go on through bones of class `rest` radii going linearly, by length along the
// chain, from `start_m` to `end_m`: every bone of a chain then leans alike, so where the chain
// runs straight its surface is one cone (no crease where two nearly tangent cones cross).
void TaperChain(const anim::Skeleton& skeleton, const std::vector<anim::BoneRole>& roles,
                BoneClass first, BoneClass rest, double start_m, double end_m, ActorBody* body) {
    const auto parents = skeleton.parents();
    const auto drawn = [&](int b) { return body->radii[b].start > 0.0f; };
    for (int b = 1; b < skeleton.num_bones(); ++b) {
        if (roles[b].bone_class != first || !drawn(b)) continue;
        const int p = parents[b];
        if (first == rest && p > 0 && roles[p].bone_class == rest) continue;  // inside a chain
        // b starts a chain: collect it (one child of each class `rest` goes on).
        std::vector<int> chain{b};
        for (bool more = true; more;) {
            more = false;
            for (int c = chain.back() + 1; c < skeleton.num_bones(); ++c) {
                if (parents[c] == chain.back() && roles[c].bone_class == rest && drawn(c)) {
                    chain.push_back(c);
                    more = true;
                    break;
                }
            }
        }
        double total = 0;
        for (const int c : chain) total += skeleton.bone(c).length;
        double along = 0;
        for (const int c : chain) {
            const double r0 = start_m + (end_m - start_m) * along / total;
            along += skeleton.bone(c).length;
            const double r1 = start_m + (end_m - start_m) * along / total;
            body->radii[c] = {static_cast<float>(r0), static_cast<float>(r1)};
        }
    }
}

// Each drawn bone starting from a drawn bone of another colour (a thigh from the pelvis, an
// upper arm from the shoulder) starts in that colour and blends to its own over one radius
// (from 0.3 to 1.3 radii past the joint: where the two surfaces cross).
void BlendAtJoints(const anim::Skeleton& skeleton, ActorBody* body) {
    const auto parents = skeleton.parents();
    body->start_color = body->color;
    body->blend_m.assign(body->color.size(), 0.0f);
    for (int b = 1; b < skeleton.num_bones(); ++b) {
        if (body->radii[b].start <= 0.0f) continue;
        int p = parents[b];
        while (p > 0 && body->radii[p].start <= 0.0f) p = parents[p];  // past zero-length bones
        if (p <= 0 || body->color[p] == body->color[b]) continue;
        body->start_color[b] = body->color[p];
        body->blend_m[b] = body->radii[b].start;
    }
}

}  // namespace

ActorStyle TintedStyle(const Eigen::Vector3f& centre, float tint) {
    ActorStyle style;
    style.centre = centre;
    style.left = centre + tint * (kLeftTint - centre);
    style.right = centre + tint * (kRightTint - centre);
    return style;
}

BoneRadii RadiiOf(BoneClass c, double length_m, double size_m) {
    // Fractions of the skeleton's size at the bone's start and end, from a 1.75 m mannequin's
    // radii. A limb's end radius is the next bone's start radius, so the limb tapers smoothly
    // through its joints.
    double start = 0, end = 0;
    switch (c) {
        case BoneClass::kTorso:  // given per bone along the spine (MakeActorBody)
            start = end = kWaistFraction;
            break;
        case BoneClass::kPelvis:
            start = end = 0.046;
            break;
        case BoneClass::kNeck:
        case BoneClass::kHead:
            start = end = 0.024;
            break;
        case BoneClass::kShoulder:
            start = end = 0.030;
            break;
        case BoneClass::kUpperArm:
            start = 0.030, end = 0.023;
            break;
        case BoneClass::kForearm:
            start = 0.023, end = 0.017;
            break;
        case BoneClass::kHand:
            start = 0.017, end = 0.015;
            break;
        case BoneClass::kFinger:
            start = 0.012, end = 0.009;
            break;
        case BoneClass::kThigh:
            start = 0.046, end = 0.033;
            break;
        case BoneClass::kShin:
            start = 0.033, end = 0.022;
            break;
        case BoneClass::kFoot:
            start = 0.022, end = 0.017;
            break;
        case BoneClass::kToe:
            start = 0.017, end = 0.013;
            break;
        case BoneClass::kOther: {
            // Unrecognised: a sixth of its length, within a finger's and a shoulder's radius.
            const auto r =
                static_cast<float>(std::clamp(length_m * 0.16, 0.010 * size_m, 0.028 * size_m));
            return {r, r};
        }
    }
    return {static_cast<float>(start * size_m), static_cast<float>(end * size_m)};
}

ActorBody MakeActorBody(const anim::Skeleton& skeleton, const ActorStyle& style) {
    const std::vector<anim::BoneRole> roles = anim::ClassifyBones(skeleton);
    const double size = SkeletonSize(skeleton);
    ActorBody body;
    body.specular = style.specular;
    body.radii.assign(roles.size(), BoneRadii{});
    body.color.assign(roles.size(), style.centre);
    for (int b = 1; b < skeleton.num_bones(); ++b) {
        const double length = skeleton.bone(b).length;
        const anim::BoneRole role = roles[b];
        // The pelvis and shoulders belong to the trunk: only the limbs take the side's tint.
        const bool trunk =
            role.bone_class == BoneClass::kPelvis || role.bone_class == BoneClass::kShoulder;
        body.color[b] = trunk                                 ? style.centre
                        : role.side == anim::BodySide::kLeft  ? style.left
                        : role.side == anim::BodySide::kRight ? style.right
                                                              : style.centre;
        if (length <= kMinBoneLengthM) continue;
        body.radii[b] = RadiiOf(role.bone_class, length, size);
        if (role.bone_class == BoneClass::kHead) {
            body.head = b;
            body.head_radius = static_cast<float>(0.060 * size);
            body.head_inset = static_cast<float>(std::min(0.034 * size, 0.5 * length));
            body.head_color = style.centre;
        }
    }
    TaperChain(skeleton, roles, BoneClass::kTorso, BoneClass::kTorso, kWaistFraction * size,
               kChestFraction * size, &body);
    for (const auto& [upper, lower] : {std::pair{BoneClass::kUpperArm, BoneClass::kForearm},
                                       std::pair{BoneClass::kThigh, BoneClass::kShin}}) {
        TaperChain(skeleton, roles, upper, lower, RadiiOf(upper, 0, size).start,
                   RadiiOf(lower, 0, size).end, &body);
    }
    BlendAtJoints(skeleton, &body);
    return body;
}

void BuildActorGeometry(const anim::Skeleton& skeleton, const anim::WorldPose& pose,
                        const ActorBody& body, std::vector<Capsule>* out) {
    const auto parents = skeleton.parents();
    for (int b = 1; b < skeleton.num_bones(); ++b) {
        const BoneRadii& r = body.radii[b];
        if (r.start <= 0.0f) continue;
        const Eigen::Vector3f start = pose.positions[parents[b]].cast<float>();
        const Eigen::Vector3f end = pose.positions[b].cast<float>();
        out->push_back({start, end, r.start, body.color[b], body.specular, 1.0f, r.end,
                        body.start_color[b], body.blend_m[b]});
    }
    if (body.head >= 0) {
        const Eigen::Vector3f start = pose.positions[parents[body.head]].cast<float>();
        const Eigen::Vector3f end = pose.positions[body.head].cast<float>();
        const Eigen::Vector3f centre = end - (end - start).normalized() * body.head_inset;
        out->push_back({centre, centre, body.head_radius, body.head_color, body.specular});
    }
}

}  // namespace mocap::scene
