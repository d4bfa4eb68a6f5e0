// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "pipeline/frame_pipeline.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <new>
#include <optional>
#include <thread>
#include <vector>

#include "core/bounded_queue.h"
#include "core/cpu_time.h"
#include "pipeline/interrupt.h"

namespace mocap::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

core::Expected<PipelineStats> RunFramePipeline(int count, const std::function<int(int)>& frame_at,
                                               const RenderFrameFn& render, io::FrameSink* sink,
                                               const PipelineOptions& options) {
    const auto start = Clock::now();
    const double cpu_start = core::ProcessCpuSeconds();
    const int slot_count = std::max(2, options.slots);
    std::vector<FrameSlot> slots(static_cast<std::size_t>(slot_count));
    core::BoundedQueue<int> free_slots(slots.size()), full_slots(slots.size());
    for (int i = 0; i < slot_count; ++i) free_slots.Push(i);

    PipelineStats stats;
    std::atomic<int> sunk{0};
    std::atomic<bool> sink_failed{false};
    std::optional<core::Error> sink_error;          // written by the sink thread before sink_failed
    double sink_seconds = 0, sink_cpu_seconds = 0;  // read after join
    const bool linear = sink->wants_linear();

    // The sink thread's body; an exception (std::bad_alloc from an encoder or a library) must
    // not escape a thread function (std::terminate): it becomes the sink's error.
    auto sink_loop = [&] {
        while (auto index = full_slots.Pop()) {
            const FrameSlot& slot = slots[static_cast<std::size_t>(*index)];
            io::Frame frame;
            frame.number = slot.number;
            if (linear) {
                frame.linear = slot.linear.view();
            } else {
                frame.rgba = slot.rgba.view();
                frame.changed = slot.changed;
            }
            const auto t0 = Clock::now();
            const double cpu0 = core::ThreadCpuSeconds();
            auto written = sink->Write(frame);
            sink_seconds += SecondsSince(t0);
            sink_cpu_seconds += core::ThreadCpuSeconds() - cpu0;
            if (!written) {
                sink_error = written.error();
                sink_failed.store(true, std::memory_order_release);
                free_slots.Close();  // wakes the renderer
                return;
            }
            sunk.fetch_add(1, std::memory_order_relaxed);
            free_slots.Push(*index);
        }
    };
    std::thread sink_thread([&] {
        try {
            sink_loop();
        } catch (const std::bad_alloc&) {
            sink_error = core::Error(core::ErrorKind::kOutput,
                                     "out of memory while encoding (no output was kept)");
        } catch (const std::exception& e) {
            sink_error =
                core::Error(core::ErrorKind::kInternal,
                            fmt::format("unexpected failure while encoding: {}", e.what()));
        }
        if (sink_error) {
            sink_failed.store(true, std::memory_order_release);
            free_slots.Close();
        }
    });
    // Whatever leaves this function (a return, or an exception from `render` such as
    // std::bad_alloc, which unwinds to the command), the sink thread is stopped and joined
    // first: destroying a joinable std::thread calls std::terminate.
    struct Joiner {
        std::thread* thread;
        core::BoundedQueue<int>* full;
        ~Joiner() {
            full->Close();
            if (thread->joinable()) thread->join();
        }
    } joiner{&sink_thread, &full_slots};

    std::optional<core::Error> render_error;
    const int total = count;
    for (int i = 0; i < count; ++i) {
        const int k = frame_at(i);
        if (options.interrupted) {
            if (const int signal = options.interrupted()) {
                render_error = InterruptedError(signal, k);
                break;
            }
        }
        auto index = free_slots.Pop();
        if (!index) break;  // the sink failed
        FrameSlot& slot = slots[static_cast<std::size_t>(*index)];
        slot.number = k;
        slot.changed.reset();
        const auto t0 = Clock::now();
        auto rendered = render(k, &slot);
        stats.render_s += SecondsSince(t0);
        if (!rendered) {
            render_error = rendered.error();
            break;
        }
        if (!full_slots.Push(*index)) break;
        if (options.progress) options.progress(sunk.load(std::memory_order_relaxed), total);
    }
    full_slots.Close();
    sink_thread.join();  // (Joiner then has nothing to do)
    stats.sink_s = sink_seconds;
    stats.sink_cpu_s = sink_cpu_seconds;
    stats.frames = sunk.load();
    if (sink_failed.load(std::memory_order_acquire)) return *sink_error;
    if (render_error) return *render_error;
    const auto t0 = Clock::now();
    const double cpu0 = core::ThreadCpuSeconds();
    if (auto finished = sink->Finish(); !finished) return finished.error();
    stats.sink_s += SecondsSince(t0);
    stats.sink_cpu_s += core::ThreadCpuSeconds() - cpu0;
    if (options.progress) options.progress(stats.frames, total);
    stats.seconds = SecondsSince(start);
    stats.cpu_s = core::ProcessCpuSeconds() - cpu_start;
    return stats;
}

}  // namespace mocap::pipeline
