// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Joins video files end to end without re-encoding: the packets of each part are copied into
// one file, with timestamps continued frame by frame. The parts must share codec, size, pixel
// format, frame rate and codec headers (extradata) — what `render --frames A:B` gives for
// consecutive ranges with the same settings, since every part starts with a key frame of a
// closed GOP. The output container comes from its extension; written safely (see muxer.h).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/expected.h"

namespace mocap::video {

struct ConcatSummary {
    std::int64_t frames = 0;  // video packets written
    std::uint64_t bytes = 0;  // size of the output file
};

// Fails with kInput naming the first part that cannot be read or does not match the first part,
// kOutput if the output cannot be written (nothing is left under its name).
core::Expected<ConcatSummary> ConcatVideos(std::span<const std::string> parts,
                                           const std::string& output_path);

}  // namespace mocap::video
