// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// FrameScene: everything one frame shows, as plain lists (no GL): capsules for bones, spheres for
// joints and the ball, the floor, the sky, the sun and the camera. Built per output frame from
// world poses (BuildActorGeometry); the renderer draws it. Colours are linear RGB.
#pragma once

#include <string_view>
#include <vector>

#include "anim/pose.h"
#include "scene/camera.h"

namespace mocap::scene {

struct Capsule {
    Eigen::Vector3f start;
    Eigen::Vector3f end;  // equal to start for a sphere
    float radius = 0.0f;  // metres
    Eigen::Vector3f color{0.8f, 0.8f, 0.8f};
    float specular = 0.3f;
    // 1: solid. Below 1: a ghost, drawn translucent over the solid ones (as one layer: its
    // nearest surface only) and casting no shadow.
    float opacity = 1.0f;
};

enum class SkyPreset { kDay, kDusk, kStudio };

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

struct ActorStyle {
    Eigen::Vector3f color{0.85f, 0.36f, 0.20f};      // linear albedo
    Eigen::Vector3f left_tint{0.90f, 0.95f, 1.10f};  // multiplies the colour of left-side bones
    float bone_radius_fraction = 0.16f;              // capsule radius / bone length
    float min_radius_m = 0.018f;
    float max_radius_m = 0.065f;
    float joint_radius_scale = 1.1f;  // joint sphere radius / the thickest bone meeting there
    float joint_shade = 0.7f;         // joint sphere colour / that bone's colour
};

// Appends to `out` a capsule for every bone with length (radius from its length), a head, and a
// sphere at every joint where two or more such bones meet (outside the head).
void BuildActorGeometry(const anim::Skeleton& skeleton, const anim::WorldPose& pose,
                        const ActorStyle& style, std::vector<Capsule>* out);

}  // namespace mocap::scene
