// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "pipeline/frame_pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <new>
#include <optional>
#include <thread>
#include <utility>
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

// The frames in flight: slots shared by every render worker. A worker takes a free slot, then
// the next output frame, renders it there and files it under that frame; the sink takes the
// frames in output order and gives their slots back. A frame is taken only with a slot in hand
// and a slot comes back only once its frame is written, so the frames in flight are at most
// the slots, and consecutive: frame i is filed at i % slots, which no other frame in flight
// shares.
class SlotPool {
  public:
    explicit SlotPool(int count)
        : slots_(static_cast<std::size_t>(count)), free_(slots_.size()), filed_(slots_.size()) {
        for (int i = 0; i < count; ++i) free_.Push(i);
    }
    FrameSlot& slot(int index) { return slots_[static_cast<std::size_t>(index)]; }

    // A free slot (waiting for one), or nullopt once closed (the queue would still hand out
    // what it holds, for work no one will write).
    std::optional<int> TakeFree() {
        const auto index = free_.Pop();
        return closed_ ? std::nullopt : index;
    }
    void GiveBack(int index) { free_.Push(index); }
    // The next output frame to render, counting from 0 (past the last once all are taken).
    int TakeFrame() { return next_frame_.fetch_add(1); }

    // Files `index` as frame `frame`'s slot, rendered.
    void File(int frame, int index) {
        std::lock_guard lock(mutex_);
        filed_[Key(frame)] = index;
        filed_changed_.notify_all();
    }
    // Frame `frame`'s slot once it is filed (waiting for it), or nullopt once closed.
    std::optional<int> TakeFiled(int frame) {
        std::unique_lock lock(mutex_);
        filed_changed_.wait(lock, [&] { return closed_ || filed_[Key(frame)].has_value(); });
        if (closed_) return std::nullopt;
        return std::exchange(filed_[Key(frame)], std::nullopt);
    }

    // Stops the run: every wait ends, and no more slots are handed out.
    void Close() {
        free_.Close();
        std::lock_guard lock(mutex_);
        closed_ = true;
        filed_changed_.notify_all();
    }

  private:
    std::size_t Key(int frame) const { return static_cast<std::size_t>(frame) % slots_.size(); }
    std::vector<FrameSlot> slots_;
    core::BoundedQueue<int> free_;
    std::atomic<int> next_frame_{0};
    std::mutex mutex_;
    std::condition_variable filed_changed_;
    std::vector<std::optional<int>> filed_;  // by Key(frame): that frame's slot, rendered
    std::atomic<bool> closed_{false};        // set under mutex_, so that no wait misses it
};

// How one render worker did.
struct WorkerRecord {
    bool took_part = true;  // false: its `enter` left the frames to the others
    double render_s = 0;
    // The first failure: the output index of the frame it happened at (-1: before any), and
    // the error.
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
    // The sink takes the frames in order: with two render threads, four slots each (eight in
    // the pool) let one run ahead while the other or the encoder lags (shoot.amc at 720p, when
    // each thread had slots of its own: 2.96 -> 2.79 s against two each; a slot holds only the
    // rectangle that changed, so +3 MB; a following camera's whole frames, +14 MB). See
    // docs/performance.md.
    return std::max(2, options.slots > 0 ? options.slots : workers == 1 ? 3 : 4);
}

core::Expected<PipelineStats> RunFramePipeline(int count, const std::function<int(int)>& frame_at,
                                               const RenderFrameFn& render, io::FrameSink* sink,
                                               const PipelineOptions& options) {
    const auto start = Clock::now();
    const double cpu_start = core::ProcessCpuSeconds();
    const int workers = 1 + static_cast<int>(options.extra_workers.size());
    SlotPool pool(workers * SlotsPerWorker(options, workers));
    std::vector<WorkerRecord> records(static_cast<std::size_t>(workers));

    PipelineStats stats;
    std::atomic<int> sunk{0};
    std::optional<core::Error> sink_error;          // written by the sink thread, read after join
    double sink_seconds = 0, sink_cpu_seconds = 0;  // read after join
    const bool linear = sink->wants_linear();

    auto sink_loop = [&] {
        for (int i = 0; i < count; ++i) {
            const auto index = pool.TakeFiled(i);
            if (!index) return;  // a worker stopped
            const FrameSlot& slot = pool.slot(*index);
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
            pool.GiveBack(*index);
        }
    };
    // Worker w renders the next frame not yet taken, until none is left or anyone fails; a
    // failure stops everyone.
    auto render_loop = [&](int w, const RenderFrameFn& render_frame, bool calling_thread) {
        WorkerRecord& record = records[static_cast<std::size_t>(w)];
        while (const auto index = pool.TakeFree()) {
            const int i = pool.TakeFrame();
            if (i >= count) {
                pool.GiveBack(*index);  // for another worker waiting, to see the end too
                return;
            }
            const int k = frame_at(i);
            if (options.interrupted) {
                if (const int signal = options.interrupted()) {
                    record.failure.emplace(i, InterruptedError(signal, k));
                    return pool.Close();
                }
            }
            FrameSlot& slot = pool.slot(*index);
            slot.number = k;
            slot.changed.reset();
            slot.previous = i > 0 ? std::optional<int>(frame_at(i - 1)) : std::nullopt;
            const auto t0 = Clock::now();
            auto rendered = render_frame(k, &slot);
            record.render_s += SecondsSince(t0);
            if (!rendered) {
                record.failure.emplace(i, rendered.error());
                return pool.Close();
            }
            pool.File(i, *index);
            if (calling_thread && options.progress) {
                options.progress(sunk.load(std::memory_order_relaxed), count);
            }
        }
    };

    std::vector<std::thread> threads;
    // Whatever leaves this function (a return, or an exception from `render` such as
    // std::bad_alloc, which unwinds to the command), every thread is stopped and joined first:
    // destroying a joinable std::thread calls std::terminate.
    struct Joiner {
        std::vector<std::thread>* threads;
        SlotPool* pool;
        ~Joiner() {
            pool->Close();
            for (std::thread& t : *threads) {
                if (t.joinable()) t.join();
            }
        }
    } joiner{&threads, &pool};
    threads.emplace_back([&] {
        try {
            sink_loop();
        } catch (const std::exception& e) {
            sink_error = ErrorOf(e, "encoding");
        }
        if (sink_error) pool.Close();
    });
    for (int w = 1; w < workers; ++w) {
        threads.emplace_back([&, w] {
            const RenderWorker& worker = options.extra_workers[static_cast<std::size_t>(w - 1)];
            WorkerRecord& record = records[static_cast<std::size_t>(w)];
            try {
                if (auto entered = worker.enter(); !entered) {
                    record.failure.emplace(-1, entered.error());
                    pool.Close();
                } else if (!*entered) {
                    record.took_part = false;
                } else {
                    render_loop(w, worker.render, false);
                }
            } catch (const std::exception& e) {
                record.failure.emplace(-1, ErrorOf(e, "rendering"));
                pool.Close();
            }
            if (worker.leave) worker.leave();
        });
    }
    render_loop(0, render, true);
    for (std::thread& t : threads) t.join();  // (Joiner then has nothing to do)

    stats.sink_s = sink_seconds;
    stats.sink_cpu_s = sink_cpu_seconds;
    stats.frames = sunk.load();
    const auto took_part = std::count_if(records.begin(), records.end(),
                                         [](const WorkerRecord& r) { return r.took_part; });
    for (const WorkerRecord& record : records) stats.render_s += record.render_s / took_part;
    if (sink_error) return *sink_error;
    const WorkerRecord* failed = nullptr;
    for (const WorkerRecord& record : records) {
        if (record.failure && (!failed || record.failure->first < failed->failure->first)) {
            failed = &record;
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
