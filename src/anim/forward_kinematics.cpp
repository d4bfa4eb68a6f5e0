// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/forward_kinematics.h"

#include <algorithm>

namespace mocap::anim {

void ForwardKinematics(const Skeleton& skeleton, const LocalPose& local, WorldPose* world) {
    const int n = skeleton.num_bones();
    CHECK_EQ(static_cast<int>(local.rotations.size()), n);
    CHECK_EQ(static_cast<int>(local.translations.size()), n);
    CHECK_EQ(static_cast<int>(local.length_deltas.size()), n);
    CHECK_EQ(static_cast<int>(world->positions.size()), n);
    CHECK_EQ(static_cast<int>(world->orientations.size()), n);

    const auto parents = skeleton.parents();
    const auto frame_offsets = skeleton.frame_offsets();
    const auto local_offsets = skeleton.local_offsets();
    math::Vec3* positions = world->positions.data();
    math::Quat* orientations = world->orientations.data();
    const math::Quat* rotations = local.rotations.data();

    orientations[0] = frame_offsets[0] * rotations[0];
    positions[0] = skeleton.root_position() + local.translations[0];
    for (int b = 1; b < n; ++b) {
        const int p = parents[b];
        orientations[b] = orientations[p] * frame_offsets[b] * rotations[b];
        positions[b] = positions[p] + orientations[b] * local_offsets[b];
    }

    // Rare channels, applied as corrections so the common path above stays branch-free. A bone
    // translation moves the bone and its whole subtree; a length change moves the subtree beyond
    // the bone's end. Bones are in DFS order, so a subtree is the contiguous run of bones after b
    // whose depth is greater.
    auto shift_subtree = [&](int first, int last_exclusive, const math::Vec3& delta) {
        for (int d = first; d < last_exclusive; ++d) positions[d] += delta;
    };
    auto subtree_end = [&](int b) {
        int end = b + 1;
        while (end < n) {
            int a = parents[end];
            while (a != Skeleton::kNoParent && a != b) a = parents[a];
            if (a != b) break;
            ++end;
        }
        return end;
    };
    for (const std::int16_t b : skeleton.translating_bones()) {
        if (b == 0) continue;
        const math::Vec3& t = local.translations[b];
        if (t.isZero(0.0)) continue;
        const math::Quat parent_frame = orientations[parents[b]] * frame_offsets[b];
        shift_subtree(b, subtree_end(b), parent_frame * t);
    }
    for (const std::int16_t b : skeleton.lengthening_bones()) {
        const double dl = local.length_deltas[b];
        if (dl == 0.0) continue;
        const BoneInfo& info = skeleton.bone(b);
        if (info.length <= 0.0 && info.direction.isZero(0.0)) continue;
        const math::Vec3 delta = orientations[b] * (info.axis.conjugate() * info.direction) * dl;
        shift_subtree(b, subtree_end(b), delta);
    }
}

WorldPose RestPose(const Skeleton& skeleton) {
    const LocalPose local(skeleton);
    WorldPose world(skeleton);
    ForwardKinematics(skeleton, local, &world);
    return world;
}

double RestHeight(const Skeleton& skeleton) {
    const WorldPose rest = RestPose(skeleton);
    double lo = rest.positions[0].y();
    double hi = lo;
    for (const math::Vec3& p : rest.positions) {
        lo = std::min(lo, p.y());
        hi = std::max(hi, p.y());
    }
    return hi - lo;
}

}  // namespace mocap::anim
