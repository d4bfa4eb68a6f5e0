// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/frame_scene.h"

#include <algorithm>

namespace mocap::scene {

std::string_view ToString(SkyPreset sky) {
    switch (sky) {
        case SkyPreset::kDay:
            return "day";
        case SkyPreset::kDusk:
            return "dusk";
        case SkyPreset::kStudio:
            return "studio";
    }
    return "?";
}

void BuildActorGeometry(const anim::Skeleton& skeleton, const anim::WorldPose& pose,
                        const ActorStyle& style, std::vector<Capsule>* out) {
    const auto parents = skeleton.parents();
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
        if (info.name == "head") {
            const Eigen::Vector3f top = end;
            const Eigen::Vector3f dir = (end - start).normalized();
            out->push_back({top - dir * 0.06f, top - dir * 0.06f, 0.105f, color, 0.35f});
        }
    }
}

}  // namespace mocap::scene
