// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The render -> encode pipeline. The calling thread (the one with the GL context current)
// renders each frame into a free slot and queues it; a second thread hands queued frames to the
// sink (colour conversion and encoding for video, image encoding for sequences) and returns the
// slot. A fixed number of slots bounds memory whatever the clip length, and frames reach the sink
// strictly in order, so the output does not depend on thread timing.
#pragma once

#include <functional>
#include <optional>

#include "core/expected.h"
#include "core/image.h"
#include "io/frame_sink.h"

namespace mocap::pipeline {

// Where a frame is rendered: `rgba` for 8-bit sinks, `linear` when the sink wants linear floats.
// `changed` (set by the render function, for a sink that accepts_changes()): only these pixels
// of `rgba` were rendered, and the frame differs from the previous one only there.
struct FrameSlot {
    int number = 0;
    core::Image rgba;
    core::FloatImage linear;
    std::optional<core::PixelRect> changed;
};

struct PipelineOptions {
    int slots = 3;  // frames in flight (rendering, queued, being encoded)
    // Called on the calling thread after each frame is rendered, with the frames the sink has
    // finished so far; for progress display. May be empty.
    std::function<void(int sunk, int total)> progress;
    // Polled before each frame; a non-zero value (a signal number) stops the run with
    // ErrorKind::kInterrupted. May be empty.
    std::function<int()> interrupted;
};

struct PipelineStats {
    int frames = 0;         // frames the sink received
    double seconds = 0;     // wall time of the whole run
    double render_s = 0;    // time the calling thread spent rendering (incl. readback)
    double sink_s = 0;      // time the sink thread spent writing (conversion + encoding)
    double cpu_s = 0;       // CPU time of the whole process (every thread) during the run
    double sink_cpu_s = 0;  // of which the sink thread's, writing and finishing
};

using RenderFrameFn = std::function<core::Expected<void>(int frame, FrameSlot* slot)>;

// Renders `count` frames, the i-th being output frame frame_at(i), with `render` and writes them
// to `sink` in that order, then calls sink->Finish(). Stops at the first error from either side
// (the sink is then not finished, so it leaves no output) and returns it.
core::Expected<PipelineStats> RunFramePipeline(int count, const std::function<int(int)>& frame_at,
                                               const RenderFrameFn& render, io::FrameSink* sink,
                                               const PipelineOptions& options);

}  // namespace mocap::pipeline
