// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/render_threads.h"

#include <thread>
#include <utility>

#include "gl/context.h"
#include "gl/gl_functions.h"

namespace mocap::app {

int RenderThreadsFor(const spec::RenderSpec& spec, bool single_view, int frames,
                     const gl::Context& context) {
    const int asked = spec.quality.render_threads;
    if (asked == 1 || !single_view || frames < 2) return 1;
    if (asked > 1) return asked;
    return context.software() && std::thread::hardware_concurrency() >= 2 ? 2 : 1;
}

core::Expected<std::unique_ptr<SecondRenderThread>> SecondRenderThread::Make(
    RenderResources* resources, gl::Context* primary, const scene::Stage& stage) {
    // Each backend keeps its own note of what is current on the thread; the thread's GL
    // dispatch is one. So the primary lets go before the companion takes the thread, and takes
    // it back after.
    primary->Release();
    auto companion = resources->CompanionContext();
    if (companion) (*companion)->Release();
    MOCAP_TRY(primary->MakeCurrent());
    if (!companion) return companion.error();
    return std::unique_ptr<SecondRenderThread>(new SecondRenderThread(*companion, stage));
}

pipeline::RenderWorker SecondRenderThread::Worker(const spec::RenderSpec& spec,
                                                  const render::RenderSettings& settings,
                                                  RenderFn render) {
    pipeline::RenderWorker worker;
    worker.enter = [this, &spec, &settings]() -> core::Expected<void> {
        MOCAP_TRY(context_->MakeCurrent());
        auto view = MakeView(spec, settings, stage_);
        if (!view) return view.error();
        view_.emplace(std::move(*view));
        return {};
    };
    worker.render = [this, render = std::move(render)](int k, pipeline::FrameSlot* slot) {
        return render(*view_, k, slot);
    };
    worker.leave = [this] {
        if (view_) readback_cpu_s_ = view_->renderer->readback_cpu_seconds();
        view_.reset();
        context_->Release();
    };
    return worker;
}

}  // namespace mocap::app
