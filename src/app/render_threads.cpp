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
    RenderResources* resources, gl::Context* primary, const spec::RenderSpec& spec,
    const render::RenderSettings& settings, const scene::Stage& stage) {
    auto companion = resources->CompanionContext();
    if (!companion) {
        MOCAP_TRY(primary->MakeCurrent());
        return companion.error();
    }
    std::unique_ptr<SecondRenderThread> second(
        new SecondRenderThread(primary, *companion, stage));
    auto view = MakeView(spec, settings, second->stage_);
    if (!view) {
        second->context_->Release();
        MOCAP_TRY(primary->MakeCurrent());
        return view.error();
    }
    second->view_.emplace(std::move(*view));
    second->context_->Release();
    MOCAP_TRY(primary->MakeCurrent());
    return second;
}

SecondRenderThread::~SecondRenderThread() {
    if (!view_) return;
    if (gl::CurrentFunctions() != &context_->functions()) (void)context_->MakeCurrent();
    view_.reset();
    context_->Release();
    (void)primary_->MakeCurrent();
}

pipeline::RenderWorker SecondRenderThread::Worker(RenderFn render) {
    pipeline::RenderWorker worker;
    worker.enter = [this] { return context_->MakeCurrent(); };
    worker.render = [this, render = std::move(render)](int k, pipeline::FrameSlot* slot) {
        return render(*view_, k, slot);
    };
    worker.leave = [this] {
        if (gl::CurrentFunctions() != &context_->functions()) return;  // `enter` failed
        readback_cpu_s_ = view_->renderer->readback_cpu_seconds();
        view_.reset();
        context_->Release();
    };
    return worker;
}

}  // namespace mocap::app
