// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "pipeline/frame_pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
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

// One render worker's slots, its queues of free and rendered slots (indices into `slots`), and
// how it did. The sink takes its frames from `full` in order and gives the slots back to `free`.
struct Lane {
    explicit Lane(int slot_count)
        : slots(static_cast<std::size_t>(slot_count)), free(slots.size()), full(slots.size()) {
        for (int i = 0; i < slot_count; ++i) free.Push(i);
    }
    std::vector<FrameSlot> slots;
    core::BoundedQueue<int> free, full;
    double render_s = 0;
    // The first failure: the output index of the frame it happened at, and the error.
    std::optional<std::pair<int, core::Error>> failure;
};

// An exception out of a worker or the sink (std::bad_alloc from an encoder or a library) as an
// error: one must not escape a thread function (std::terminate).
core::Error ErrorOf(const std::exception& e, const char* doing) {
    if (dynamic_cast<const std::bad_alloc*>(&e)) {
        return core::Error(core::ErrorKind::kOutput,
                           fmt::format("out of memory while {} (no output was kept)", doing));
    }
    return core::Error(core::ErrorKind::kInternal,
                       fmt::format("unexpected failure while {}: {}", doing, e.what()));
}

}  // namespace

int SlotsPerWorker(const PipelineOptions& options, int workers) {
    // Two render threads are handed frames in turn, and the sink takes them in order: four
    // slots each let one run ahead while the other or the encoder lags (shoot.amc at 720p:
    // 2.96 -> 2.79 s against two each; a slot holds only the rectangle that changed, so +3 MB;
    // a following camera's whole frames, +14 MB). See docs/performance.md.
    return std::max(2, options.slots > 0 ? options.slots : workers == 1 ? 3 : 4);
}

core::Expected<PipelineStats> RunFramePipeline(int count, const std::function<int(int)>& frame_at,
                                               const RenderFrameFn& render, io::FrameSink* sink,
                                               const PipelineOptions& options) {
    const auto start = Clock::now();
    const double cpu_start = core::ProcessCpuSeconds();
    const int workers = 1 + static_cast<int>(options.extra_workers.size());
    const int per_worker = SlotsPerWorker(options, workers);
    std::vector<std::unique_ptr<Lane>> lanes;
    for (int w = 0; w < workers; ++w) lanes.push_back(std::make_unique<Lane>(per_worker));
    auto stop_all = [&] {
        for (auto& lane : lanes) {
            lane->free.Close();
            lane->full.Close();
        }
    };

    PipelineStats stats;
    std::atomic<int> sunk{0};
    std::optional<core::Error> sink_error;          // written by the sink thread, read after join
    double sink_seconds = 0, sink_cpu_seconds = 0;  // read after join
    const bool linear = sink->wants_linear();

    // Frame i comes from lane i % workers: the frames reach the sink in output order.
    auto sink_loop = [&] {
        for (int i = 0; i < count; ++i) {
            Lane& lane = *lanes[static_cast<std::size_t>(i % workers)];
            const auto index = lane.full.Pop();
            if (!index) return;  // a worker stopped
            const FrameSlot& slot = lane.slots[static_cast<std::size_t>(*index)];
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
                return;
            }
            sunk.fetch_add(1, std::memory_order_relaxed);
            lane.free.Push(*index);
        }
    };
    // Worker w's frames, in order, until the end or the first failure (anyone's).
    auto render_loop = [&](int w, const RenderFrameFn& render_frame, bool calling_thread) {
        Lane& lane = *lanes[static_cast<std::size_t>(w)];
        for (int i = w; i < count; i += workers) {
            const int k = frame_at(i);
            if (options.interrupted) {
                if (const int signal = options.interrupted()) {
                    lane.failure.emplace(i, InterruptedError(signal, k));
                    break;
                }
            }
            const auto index = lane.free.Pop();
            if (!index) break;  // another worker or the sink failed
            FrameSlot& slot = lane.slots[static_cast<std::size_t>(*index)];
            slot.number = k;
            slot.changed.reset();
            slot.previous = i > 0 ? std::optional<int>(frame_at(i - 1)) : std::nullopt;
            const auto t0 = Clock::now();
            auto rendered = render_frame(k, &slot);
            lane.render_s += SecondsSince(t0);
            if (!rendered) {
                lane.failure.emplace(i, rendered.error());
                break;
            }
            if (!lane.full.Push(*index)) break;
            if (calling_thread && options.progress) {
                options.progress(sunk.load(std::memory_order_relaxed), count);
            }
        }
    };
    // A worker's lane once it is done: a failure stops everyone; else the sink drains what is
    // queued there, then ends.
    auto end_lane = [&](Lane& lane) {
        if (lane.failure) stop_all();
        lane.full.Close();
    };

    std::vector<std::thread> threads;
    // Whatever leaves this function (a return, or an exception from `render` such as
    // std::bad_alloc, which unwinds to the command), every thread is stopped and joined first:
    // destroying a joinable std::thread calls std::terminate.
    struct Joiner {
        std::vector<std::thread>* threads;
        std::function<void()> stop;
        ~Joiner() {
            stop();
            for (std::thread& t : *threads) {
                if (t.joinable()) t.join();
            }
        }
    } joiner{&threads, stop_all};
    threads.emplace_back([&] {
        try {
            sink_loop();
        } catch (const std::exception& e) {
            sink_error = ErrorOf(e, "encoding");
        }
        if (sink_error) stop_all();
    });
    for (int w = 1; w < workers; ++w) {
        threads.emplace_back([&, w] {
            const RenderWorker& worker = options.extra_workers[static_cast<std::size_t>(w - 1)];
            Lane& lane = *lanes[static_cast<std::size_t>(w)];
            try {
                if (auto entered = worker.enter(); !entered) {
                    lane.failure.emplace(w, entered.error());
                } else {
                    render_loop(w, worker.render, false);
                }
            } catch (const std::exception& e) {
                lane.failure.emplace(w, ErrorOf(e, "rendering"));
            }
            end_lane(lane);
            if (worker.leave) worker.leave();
        });
    }
    render_loop(0, render, true);
    end_lane(*lanes[0]);
    for (std::thread& t : threads) t.join();  // (Joiner then has nothing to do)

    stats.sink_s = sink_seconds;
    stats.sink_cpu_s = sink_cpu_seconds;
    stats.frames = sunk.load();
    for (const auto& lane : lanes) stats.render_s += lane->render_s / workers;
    if (sink_error) return *sink_error;
    const Lane* failed = nullptr;
    for (const auto& lane : lanes) {
        if (lane->failure && (!failed || lane->failure->first < failed->failure->first)) {
            failed = lane.get();
        }
    }
    if (failed) return failed->failure->second;
    const auto t0 = Clock::now();
    const double cpu0 = core::ThreadCpuSeconds();
    if (auto finished = sink->Finish(); !finished) return finished.error();
    stats.sink_s += SecondsSince(t0);
    stats.sink_cpu_s += core::ThreadCpuSeconds() - cpu0;
    if (options.progress) options.progress(stats.frames, count);
    stats.seconds = SecondsSince(start);
    stats.cpu_s = core::ProcessCpuSeconds() - cpu_start;
    return stats;
}

}  // namespace mocap::pipeline
