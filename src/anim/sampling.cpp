// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/sampling.h"

#include <algorithm>
#include <cmath>

namespace mocap::anim {

void SampleClip(const Skeleton& skeleton, const Clip& clip, double source_time_s, LocalPose* pose) {
    const int last = clip.num_frames() - 1;
    const double x = std::clamp(source_time_s * clip.fps(), 0.0, static_cast<double>(last));
    int i = static_cast<int>(std::floor(x));
    double r = x - i;
    if (i >= last) {
        i = last;
        r = 0.0;
    }
    if (r == 0.0) {
        clip.GetFrame(skeleton, i, pose);
        return;
    }
    CHECK_EQ(skeleton.num_bones(), clip.num_bones());
    const auto ra = clip.rotations(i);
    const auto rb = clip.rotations(i + 1);
    for (int b = 0; b < clip.num_bones(); ++b) {
        pose->rotations[b] =
            ra[b].slerp(r, rb[b]).normalized();  // Eigen's slerp takes the short arc
    }
    const auto ta = clip.translations(i);
    const auto tb = clip.translations(i + 1);
    const auto translating = skeleton.translating_bones();
    for (std::size_t k = 0; k < translating.size(); ++k) {
        pose->translations[translating[k]] = (1.0 - r) * ta[k] + r * tb[k];
    }
    const auto la = clip.length_deltas(i);
    const auto lb = clip.length_deltas(i + 1);
    const auto lengthening = skeleton.lengthening_bones();
    for (std::size_t k = 0; k < lengthening.size(); ++k) {
        pose->length_deltas[lengthening[k]] = (1.0 - r) * la[k] + r * lb[k];
    }
}

int CountOutputFrames(const Clip& clip, double output_fps) {
    const double frames = std::floor(clip.duration() * output_fps + 1e-9 * output_fps);
    return static_cast<int>(std::min(frames, 1e9)) + 1;
}

}  // namespace mocap::anim
