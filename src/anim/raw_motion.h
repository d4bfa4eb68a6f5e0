// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// RawMotion: the channel values of a motion, frame by frame, as the file gives them (file length
// units, file angle units). Format-agnostic.
//
// Layout: each frame is a row of `channels_per_frame` doubles: the root's channels in the
// skeleton's root order, then each bone's dofs, bones in RawSkeleton order (see ChannelLayout).
// A bone absent from a frame keeps zeros (identity rotation, no translation).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "anim/raw_skeleton.h"

namespace mocap::anim {

// Offsets of each bone's values in a frame row: `offsets[0]` is the root's (always 0), and
// `offsets[i + 1]` is RawSkeleton bone i's. `channels_per_frame` is the row length.
struct ChannelLayout {
    std::vector<int> offsets;
    int channels_per_frame = 0;

    static ChannelLayout Of(const RawSkeleton& skeleton);
};

struct RawMotion {
    bool angles_in_degrees = true;
    int first_frame_number = 1;  // the number the file gives its first frame
    int num_frames = 0;
    ChannelLayout layout;
    std::vector<double> values;  // num_frames * layout.channels_per_frame
    // The file's header lines before the first frame (`#...` comments and `:KEYWORD`s), verbatim
    // without line ends, so a rewritten file keeps the input's header style.
    std::vector<std::string> header;
    // The order in which the file's first frame lists its bones (file indices: 0 = root, i + 1 =
    // RawSkeleton bone i); empty means the skeleton's order. Writers follow it.
    std::vector<int> bone_order;
    // Non-fatal findings worth telling the user (e.g. a last frame that lists fewer bones than
    // the one before it, as in files cut short at a line end), located in the file.
    std::vector<core::Error> warnings;
    // The translation or length value (tx ty tz l, any bone) largest in size, in file length
    // units, and where the file gives it: BuildClip refuses a motion whose largest one is over
    // kMaxBoneLengthM once scaled. Parsers fill it; a motion made by hand may leave it empty.
    struct LengthValue {
        double size = 0;    // |value|
        core::FileLoc loc;  // the value's place
        std::string what;   // "root tx"
    };
    LengthValue largest_length;

    std::span<const double> frame(int f) const {
        return {values.data() + static_cast<std::size_t>(f) * layout.channels_per_frame,
                static_cast<std::size_t>(layout.channels_per_frame)};
    }
};

}  // namespace mocap::anim
