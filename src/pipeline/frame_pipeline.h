// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The render -> encode pipeline. The calling thread (the one with the GL context current)
// renders each frame into a free slot and queues it; a second thread hands queued frames to the
// sink (colour conversion and encoding for video, image encoding for sequences) and returns the
// slot, or, with as many render workers as cores, the workers do (write_on_render_threads).
// Extra render workers, each on a thread of its own with its own GL context, can share
// the rendering: each worker, once it has a free slot, renders the next frame no worker has
// taken (so a worker slowed down holds up one frame, not every n-th). A fixed number of slots
// per worker, shared by all, bounds memory whatever the clip length, and frames reach the sink
// strictly in order, so the output does not depend on thread timing or on the worker count.
#pragma once

#include <functional>
#include <optional>
#include <vector>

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
    // The output frame the sink gets just before this one (none for the first): a worker that
    // did not render it works out what changed since from its number.
    std::optional<int> previous;
};

using RenderFrameFn = std::function<core::Expected<void>(int frame, FrameSlot* slot)>;

// A render worker besides the calling thread. On its own thread, `enter` runs first: it may wait
// for what the worker needs (its view, made meanwhile on another thread, while the calling
// thread already renders), and makes the worker's GL context current there. A failure stops the
// run; false leaves the frames to the other workers. Then `render` for each frame it takes, then
// `leave` (it releases the context), whatever happened. `leave` may be empty.
struct RenderWorker {
    std::function<core::Expected<bool>()> enter;
    RenderFrameFn render;
    std::function<void()> leave;
};

struct PipelineOptions {
    // Frames in flight per render worker (being rendered, queued, being encoded), in one pool:
    // with one worker 3, so that rendering and encoding overlap; with more, 4 each.
    int slots = 0;                            // 0: as above
    std::vector<RenderWorker> extra_workers;  // none: the calling thread renders every frame
    // With extra workers: the render workers also write the frames to the sink (whoever finds
    // the next frame ready while no one else writes), and there is no sink thread. For as many
    // cores as render workers: a sink thread beside them would have the three threads share two
    // cores by turns, and the frame the sink waits for rendered at two thirds of the speed (on
    // shoot.amc at 720p the cores stood idle 4% of the time). A worker whose `enter` returns
    // false then writes only.
    bool write_on_render_threads = false;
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
    double render_s = 0;    // time a worker spent rendering (incl. readback), the mean of all
    double sink_s = 0;      // time spent writing to the sink (conversion + encoding)
    double cpu_s = 0;       // CPU time of the whole process (every thread) during the run
    double sink_cpu_s = 0;  // of which writing and finishing
};

// The slots each render worker gets with `options` and `workers` render workers in all.
int SlotsPerWorker(const PipelineOptions& options, int workers);

// Renders `count` frames, the i-th being output frame frame_at(i), with `render` on the calling
// thread and options.extra_workers on theirs, and writes them to `sink` in that order, then calls
// sink->Finish(). Stops at the first error from any side (the sink is then not finished, so it
// leaves no output) and returns it: the sink's, else the earliest frame's.
core::Expected<PipelineStats> RunFramePipeline(int count, const std::function<int(int)>& frame_at,
                                               const RenderFrameFn& render, io::FrameSink* sink,
                                               const PipelineOptions& options);

}  // namespace mocap::pipeline
