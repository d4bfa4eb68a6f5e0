// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/render_threads.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <exception>
#include <utility>

#include "core/usable_cores.h"
#include "gl/context.h"
#include "gl/gl_functions.h"

namespace mocap::app {

int RenderThreadsFor(const spec::RenderSpec& spec, bool single_view, int frames,
                     const gl::Context& context) {
    const int asked = spec.quality.render_threads;
    if (asked == 1 || !single_view || frames < 2) return 1;
    if (asked > 1) return asked;
    // A second context costs address space (its driver, targets and compiled shaders), and
    // Mesa's shader compiler may crash rather than fail when it runs out: under a cap on the
    // address space (ulimit -v), auto keeps to one thread.
    rlimit limit{};
    const bool capped = getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY;
    return context.software() && !capped && core::UsableCores() >= 2 ? 2 : 1;
}

core::Expected<std::unique_ptr<SecondRenderThread>> SecondRenderThread::Make(
    RenderResources* resources, gl::Context* primary, const spec::RenderSpec& spec,
    const render::RenderSettings& settings, scene::Stage stage) {
    MOCAP_ASSIGN_OR_RETURN(gl::Context * companion, resources->CompanionContext());
    std::unique_ptr<SecondRenderThread> second(
        new SecondRenderThread(primary, companion, std::move(stage)));
    auto view = MakeView(spec, settings, second->stage_);
    if (view) second->view_.emplace(std::move(*view));
    companion->Release();
    if (!view) return view.error();  // (the destructor has no view to free)
    return second;
}

SecondRenderThread::~SecondRenderThread() {
    if (!view_) return;  // freed by the worker, on its thread
    primary_->Release();
    if (context_->MakeCurrent()) view_.reset();
    context_->Release();
    (void)primary_->MakeCurrent();
}

pipeline::RenderWorker SecondRenderThread::Worker(RenderFn render) {
    pipeline::RenderWorker worker;
    worker.enter = [this]() -> core::Expected<bool> {
        MOCAP_TRY(context_->MakeCurrent());
        return true;
    };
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

pipeline::RenderWorker JoinWhenMade(
    std::future<core::Expected<std::unique_ptr<SecondRenderThread>>> made,
    SecondRenderThread::RenderFn render, std::unique_ptr<SecondRenderThread>* second,
    std::optional<core::Error>* failure) {
    // What the three functions share (a std::function must be copyable): the thread to wait
    // for, then its own worker.
    struct Joining {
        std::future<core::Expected<std::unique_ptr<SecondRenderThread>>> made;
        SecondRenderThread::RenderFn render;
        pipeline::RenderWorker worker;
    };
    auto joining = std::make_shared<Joining>(Joining{std::move(made), std::move(render), {}});
    pipeline::RenderWorker worker;
    worker.enter = [joining, second, failure]() -> core::Expected<bool> {
        auto thread = [&]() -> core::Expected<std::unique_ptr<SecondRenderThread>> {
            try {
                return joining->made.get();
            } catch (const std::exception& e) {  // std::bad_alloc: as any failure to make it
                return core::Error(core::ErrorKind::kOutput,
                                   fmt::format("making the second render thread: {}", e.what()));
            }
        }();
        if (!thread) {
            *failure = thread.error();
            return false;
        }
        *second = std::move(*thread);
        joining->worker = (*second)->Worker(std::move(joining->render));
        return joining->worker.enter();
    };
    worker.render = [joining](int k, pipeline::FrameSlot* slot) {
        return joining->worker.render(k, slot);
    };
    worker.leave = [joining] {
        if (joining->worker.leave) joining->worker.leave();
    };
    return worker;
}

}  // namespace mocap::app
