// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/frame_scene.h"

#include <algorithm>
#include <optional>

namespace mocap::scene {

void BuildActorGeometry(const anim::Skeleton& skeleton, const anim::WorldPose& pose,
                        const ActorStyle& style, std::vector<Capsule>* out) {
    const auto parents = skeleton.parents();
    // Bones as capsules; the largest radius of the bones meeting at each joint, and how many.
    std::vector<float> joint_radius(static_cast<std::size_t>(skeleton.num_bones()), 0.0f);
    std::vector<int> joint_bones(joint_radius.size(), 0);
    std::vector<Eigen::Vector3f> joint_color(joint_radius.size(), style.color);
    std::optional<Capsule> head;
    for (int b = 1; b < skeleton.num_bones(); ++b) {
        const anim::BoneInfo& info = skeleton.bone(b);
        if (info.length <= 1e-4) continue;
        const bool left = !info.name.empty() && info.name[0] == 'l';
        Eigen::Vector3f color = style.color;
        if (left) color = color.cwiseProduct(style.left_tint).cwiseMin(1.0f);
        float radius = std::clamp(static_cast<float>(info.length) * style.bone_radius_fraction,
                                  style.min_radius_m, style.max_radius_m);
        // Hip and shoulder links are drawn thin: they are not limbs.
        if (info.name.find("hipjoint") != std::string::npos ||
            info.name.find("clavicle") != std::string::npos) {
            radius = style.min_radius_m * 1.3f;
        }
        const Eigen::Vector3f start = pose.positions[parents[b]].cast<float>();
        const Eigen::Vector3f end = pose.positions[b].cast<float>();
        out->push_back({start, end, radius, color, 0.35f});
        for (const int joint : {static_cast<int>(parents[b]), b}) {
            ++joint_bones[joint];
            if (radius > joint_radius[joint]) {
                joint_radius[joint] = radius;
                joint_color[joint] = color;
            }
        }
        if (info.name == "head") {
            const Eigen::Vector3f dir = (end - start).normalized();
            head = Capsule{end - dir * 0.06f, end - dir * 0.06f, 0.105f, color, 0.35f};
        }
    }
    // After the bones, the head, and where two or more bones meet a joint sphere slightly wider
    // than the thickest and a shade darker: the articulation (the tips keep their round caps).
    if (head) out->push_back(*head);
    for (int j = 0; j < skeleton.num_bones(); ++j) {
        if (joint_bones[j] < 2) continue;
        const Eigen::Vector3f p = pose.positions[j].cast<float>();
        if (head && (p - head->start).norm() + joint_radius[j] < head->radius) continue;
        out->push_back({p, p, joint_radius[j] * style.joint_radius_scale,
                        joint_color[j] * style.joint_shade, 0.35f});
    }
}

}  // namespace mocap::scene
