// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/raw_motion.h"

namespace mocap::anim {

ChannelLayout ChannelLayout::Of(const RawSkeleton& skeleton) {
    ChannelLayout layout;
    layout.offsets.reserve(skeleton.bones.size() + 1);
    int offset = 0;
    layout.offsets.push_back(offset);
    offset += static_cast<int>(skeleton.root_order.size());
    for (const RawBone& bone : skeleton.bones) {
        layout.offsets.push_back(offset);
        offset += static_cast<int>(bone.dofs.size());
    }
    layout.channels_per_frame = offset;
    return layout;
}

}  // namespace mocap::anim
