// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// FrameScene: everything one frame shows, as plain lists (no GL): capsules for bones, spheres for
// joints and the ball, the floor, the sky, the sun and the camera. Built per output frame from
// world poses (BuildActorGeometry); the renderer draws it. Colours are linear RGB.
#pragma once

#include <algorithm>
#include <string_view>
#include <vector>

#include "anim/bone_roles.h"
#include "anim/pose.h"
#include "anim/skeleton.h"
#include "scene/camera.h"

namespace mocap::scene {

// A round cone: the spheres centred along start..end, their radius going linearly from `radius`
// at the start to end_radius at the end (equal: a capsule; coinciding ends: a sphere).
struct Capsule {
    Eigen::Vector3f start;
    Eigen::Vector3f end;  // equal to start for a sphere
    float radius = 0.0f;  // metres, at the start
    Eigen::Vector3f color{0.8f, 0.8f, 0.8f};
    float specular = 0.3f;
    // 1: solid. Below 1: a ghost, drawn translucent over the solid ones (as one layer: its
    // nearest surface only) and casting no shadow.
    float opacity = 1.0f;
    float end_radius = -1.0f;  // metres, at the end; negative: `radius` (a capsule)
    // Near its start the surface takes `start_color`, going over to `color` between 0.3 and
    // 0.3 + blend_m / radius radii along the axis (blend_m 0: no blend), so that a limb meets a
    // part of another colour with no seam where their surfaces cross.
    Eigen::Vector3f start_color{0, 0, 0};
    float blend_m = 0.0f;

    float EndRadius() const { return end_radius < 0.0f ? radius : end_radius; }
    float MaxRadius() const { return std::max(radius, EndRadius()); }
};

enum class SkyPreset { kDay, kDusk, kStudio, kWhite };

struct Floor {
    float half_size_m = 60.0f;
};

struct FrameScene {
    std::vector<Capsule> capsules;  // bones, joints and balls; the solid ones cast shadows
    Camera camera;
    SkyPreset sky = SkyPreset::kDay;
    Floor floor;
    math::Vec3 floor_center{0, 0, 0};  // the floor quad's centre (y ignored)
};

// How an actor is drawn: a colour per side (linear albedo). The spine, head and unclassified
// bones take `centre`, left and right limbs their side's colour (see anim/bone_roles.h).
struct ActorStyle {
    Eigen::Vector3f centre{0.55f, 0.53f, 0.50f};
    Eigen::Vector3f left{0.55f, 0.53f, 0.50f};
    Eigen::Vector3f right{0.55f, 0.53f, 0.50f};
    float specular = 0.35f;
};

// The left and right limbs' tints (linear): a blue and an orange, told apart in every common
// form of colour blindness.
inline const Eigen::Vector3f kLeftTint{0.10f, 0.28f, 0.80f};
inline const Eigen::Vector3f kRightTint{0.90f, 0.36f, 0.06f};

// `centre` for the spine, and limbs moved `tint` of the way (0..1) from it to kLeftTint and
// kRightTint; tint 0 is one colour.
ActorStyle TintedStyle(const Eigen::Vector3f& centre, float tint);

// A bone's radius at its start and end (metres; 0: not drawn).
struct BoneRadii {
    float start = 0, end = 0;
};

// An actor's drawing, fixed for its skeleton: a round cone's radii and a colour per bone, and
// the head sphere. Radii are fractions of the skeleton's size (its rest pose's largest
// extent), by bone class, so any skeleton at any scale reads as a mannequin: torso and pelvis
// widest, limbs tapering to hands and feet.
struct ActorBody {
    std::vector<BoneRadii> radii;        // per bone
    std::vector<Eigen::Vector3f> color;  // per bone, linear albedo
    // Per bone: the colour of the part it starts from, where that differs (else its own), and
    // the blend's length (metres; 0: none). See Capsule.
    std::vector<Eigen::Vector3f> start_color;
    std::vector<float> blend_m;
    int head = -1;                        // the head bone, or -1: no head sphere
    float head_radius = 0;                // metres
    float head_inset = 0;                 // the sphere's centre, metres back from the bone's end
    Eigen::Vector3f head_color{0, 0, 0};  // linear albedo
    float specular = 0.35f;
};

// The radii of a bone of class `c` and length `length_m`, for a skeleton of size `size_m` (all
// metres). A torso bone's depend on its place along the spine, which MakeActorBody knows.
BoneRadii RadiiOf(anim::BoneClass c, double length_m, double size_m);

ActorBody MakeActorBody(const anim::Skeleton& skeleton, const ActorStyle& style);

// The skeleton's size (metres): its rest pose's largest extent along x, y or z, its standing
// height for an upright one. Radii, trails and contact rules scale with it.
double SkeletonSize(const anim::Skeleton& skeleton);

// Appends to `out` a round cone for every drawn bone of `skeleton` at `pose`, then the head.
// Bones meet without joint spheres: each round cone's end spheres are the joints, and a limb's
// bones share their joint's radius, so its surface runs on through the joint in one colour.
void BuildActorGeometry(const anim::Skeleton& skeleton, const anim::WorldPose& pose,
                        const ActorBody& body, std::vector<Capsule>* out);

}  // namespace mocap::scene
