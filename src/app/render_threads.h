// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The second render thread of a render whose frames are one view each: it shares the frames
// with the first (pipeline::RenderWorker), with its own GL context on the companion backend (its
// own llvmpipe screen, so the two render at once), its own copy of the stage (Stage::Build keeps
// scratch poses) and its own view (renderer, background cache and framing).
#pragma once

#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <utility>

#include "app/commands.h"
#include "app/render_views.h"
#include "core/expected.h"
#include "pipeline/frame_pipeline.h"

namespace mocap::app {

// How many threads render `spec`'s frames (spec::QualitySpec::render_threads): 1 unless each
// frame is one view of 8-bit pixels (`single_view`) and there are two frames or more; then
// the asked count, or for 0 (auto) two where `context` is llvmpipe, there are two cores and
// the address space is not capped (ulimit -v).
int RenderThreadsFor(const spec::RenderSpec& spec, bool single_view, int frames,
                     const gl::Context& context);

class SecondRenderThread {
  public:
    // Renders output frame k of `view` into `slot`.
    using RenderFn = std::function<core::Expected<void>(View& view, int k, pipeline::FrameSlot*)>;

    // Makes the companion context (resources->CompanionContext()) and a view of `stage` (its
    // own copy) with `spec` and `settings`, then releases the companion. Runs on a thread of
    // its own while the primary context, current on another, makes the first view and renders
    // the first frames (both backends' drivers build their programs and targets at once, on
    // two cores; see JoinWhenMade); it touches
    // `resources` only for its companion. Fails (kGl, kOutput when out of memory) when the
    // companion backend makes no context or the view cannot be made; the render then keeps to
    // one thread.
    static core::Expected<std::unique_ptr<SecondRenderThread>> Make(
        RenderResources* resources, gl::Context* primary, const spec::RenderSpec& spec,
        const render::RenderSettings& settings, scene::Stage stage);
    // Frees the view on the companion context if the worker has not (it never ran), leaving
    // `primary` current.
    ~SecondRenderThread();

    // The pipeline's worker: on its thread it makes the companion current, renders with
    // `render`, then frees the view and releases the context.
    pipeline::RenderWorker Worker(RenderFn render);
    const gl::Context& context() const { return *context_; }
    // CPU seconds its renderer spent reading frames back (see Renderer::readback_cpu_seconds).
    double readback_cpu_seconds() const { return readback_cpu_s_; }

  private:
    SecondRenderThread(gl::Context* primary, gl::Context* companion, scene::Stage stage)
        : primary_(primary), context_(companion), stage_(std::move(stage)) {}
    gl::Context* primary_;
    gl::Context* context_;
    scene::Stage stage_;
    std::optional<View> view_;  // made and freed with context_ current
    double readback_cpu_s_ = 0;
};

// The second render thread as a worker that joins the pipeline once `made` is ready
// (SecondRenderThread::Make, under std::async), so that the first renders meanwhile: its
// `enter` waits for it and keeps it in *second, for the caller to read once the pipeline has
// returned. When Make failed (or threw), the worker leaves the frames to the first and *failure
// says why.
pipeline::RenderWorker JoinWhenMade(
    std::future<core::Expected<std::unique_ptr<SecondRenderThread>>> made,
    SecondRenderThread::RenderFn render, std::unique_ptr<SecondRenderThread>* second,
    std::optional<core::Error>* failure);

}  // namespace mocap::app
