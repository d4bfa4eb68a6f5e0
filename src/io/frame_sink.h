// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// FrameSink: where rendered frames go, in order (an image sequence, a video file). A sink is fed
// from one thread at a time; Finish() completes the output (for a video: flushes the encoder,
// writes the trailer and renames the temporary file into place). A sink destroyed without a
// successful Finish() leaves nothing under the requested name.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/expected.h"
#include "core/image.h"

namespace mocap::io {

// One rendered frame. Exactly one of the views is set: `rgba` (sRGB bytes) for 8-bit outputs,
// `linear` (linear floats) for float formats. `number` is the absolute output frame number.
// `changed`, only for a sink that accepts_changes(): the frame differs from the one written
// before it only inside this rectangle, and `rgba` holds that rectangle alone (its size).
struct Frame {
    int number = 0;
    core::ImageView rgba;
    core::FloatImageView linear;
    std::optional<core::PixelRect> changed;
};

// CPU seconds a sink spent in one of its stages, on the thread that feeds it.
struct StageCpu {
    const char* name;  // "convert", "encode", "mux"
    double seconds = 0;
};

class FrameSink {
  public:
    virtual ~FrameSink() = default;
    // True when the sink wants linear float frames (OpenEXR) rather than sRGB bytes.
    virtual bool wants_linear() const { return false; }
    // True when the sink keeps the previous frame, so that a Frame may bring only what
    // changed (Frame::changed).
    virtual bool accepts_changes() const { return false; }
    virtual core::Expected<void> Write(const Frame& frame) = 0;
    virtual core::Expected<void> Finish() = 0;
    // Bytes written so far (for the summary).
    virtual std::uint64_t bytes_written() const = 0;
    // One line describing the output (format, codec, options), for --verbose.
    virtual std::string Describe() const = 0;
    // Its stages' CPU time so far, for the summary; empty where it does not break it down.
    virtual std::vector<StageCpu> StageCpuSeconds() const { return {}; }
};

}  // namespace mocap::io
