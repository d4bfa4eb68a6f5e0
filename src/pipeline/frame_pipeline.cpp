// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "pipeline/frame_pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <new>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "core/cpu_time.h"
#include "pipeline/interrupt.h"

namespace mocap::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// The frames in flight: slots shared by every render worker. A worker takes a free slot, then
// the next output frame, renders it there and files it under that frame; the frames are written
// to the sink in output order and their slots given back. A frame is taken only with a slot in
// hand and a slot comes back only once its frame is written, so the frames in flight are at most
// the slots, and consecutive: frame i is filed at i % slots, which no other frame in flight
// shares. One mutex guards it all; `generation_` counts its changes, so that a thread that found
// nothing to do can wait for the next one without missing it.
class SlotPool {
  public:
    explicit SlotPool(int count) : slots_(static_cast<std::size_t>(count)), filed_(slots_.size()) {
        for (int i = count - 1; i >= 0; --i) free_.push_back(i);
    }
    FrameSlot& slot(int index) { return slots_[static_cast<std::size_t>(index)]; }

    // A free slot (waiting for one), or nullopt once closed.
    std::optional<int> TakeFree() {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return closed_ || !free_.empty(); });
        return closed_ ? std::nullopt : std::optional<int>(PopFree());
    }
    // A free slot without waiting; else nullopt.
    std::optional<int> TryTakeFree() {
        std::lock_guard lock(mutex_);
        if (closed_ || free_.empty()) return std::nullopt;
        return PopFree();
    }
    void GiveBack(int index) {
        std::lock_guard lock(mutex_);
        free_.push_back(index);
        Changed();
    }
    // The next output frame to render, counting from 0 (past the last once all are taken).
    int TakeFrame() { return next_frame_.fetch_add(1); }

    // Files `index` as frame `frame`'s slot, rendered.
    void File(int frame, int index) {
        std::lock_guard lock(mutex_);
        filed_[Key(frame)] = index;
        Changed();
    }
    // Frame `frame`'s slot once it is filed (waiting for it), or nullopt once closed.
    std::optional<int> TakeFiled(int frame) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return closed_ || filed_[Key(frame)].has_value(); });
        if (closed_) return std::nullopt;
        return std::exchange(filed_[Key(frame)], std::nullopt);
    }

    // For sinks written by the render workers (PipelineOptions::write_on_render_threads): the
    // next frame in output order and its slot, when it is filed and no other thread is writing
    // one; the caller writes it, then calls Written (or Close). Nullopt otherwise, and in `seen`
    // the state to wait past.
    std::optional<std::pair<int, int>> ClaimNextToWrite(std::uint64_t* seen) {
        std::lock_guard lock(mutex_);
        *seen = generation_;
        std::optional<int>& filed = filed_[Key(next_to_write_)];
        if (closed_ || writing_ || !filed) return std::nullopt;
        writing_ = true;
        return std::pair{next_to_write_, *std::exchange(filed, std::nullopt)};
    }
    void Written(int index) {
        std::lock_guard lock(mutex_);
        writing_ = false;
        ++next_to_write_;
        free_.push_back(index);
        Changed();
    }
    // Frames written so far (Written).
    int written() {
        std::lock_guard lock(mutex_);
        return next_to_write_;
    }

    // Waits until the pool has changed since `seen` (a slot freed, a frame filed or written), or
    // is closed.
    void WaitPast(std::uint64_t seen) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return closed_ || generation_ != seen; });
    }

    // Stops the run: every wait ends, and no more slots or frames are handed out.
    void Close() {
        std::lock_guard lock(mutex_);
        closed_ = true;
        Changed();
    }
    bool closed() {
        std::lock_guard lock(mutex_);
        return closed_;
    }

  private:
    std::size_t Key(int frame) const { return static_cast<std::size_t>(frame) % slots_.size(); }
    int PopFree() {
        const int index = free_.back();
        free_.pop_back();
        return index;
    }
    void Changed() {
        ++generation_;
        changed_.notify_all();
    }
    std::vector<FrameSlot> slots_;
    std::atomic<int> next_frame_{0};
    std::mutex mutex_;  // guards what follows
    std::condition_variable changed_;
    std::vector<int> free_;                  // free slots, taken from the back
    std::vector<std::optional<int>> filed_;  // by Key(frame): that frame's slot, rendered
    int next_to_write_ = 0;                  // ClaimNextToWrite's next frame
    bool writing_ = false;                   // a frame is claimed and being written
    std::uint64_t generation_ = 0;
    bool closed_ = false;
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
    std::optional<core::Error> sink_error;  // written by the thread writing, read after join
    double sink_seconds = 0, sink_cpu_seconds = 0;  // read after join
    const bool linear = sink->wants_linear();

    // Writes slot `index` to the sink; false (sink_error set, the pool closed) on a failure.
    // One thread at a time: the sink thread, or the render worker that claimed the frame.
    auto write_slot = [&](int index) {
        const FrameSlot& slot = pool.slot(index);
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
        // An exception out of the sink (std::bad_alloc from an encoder) is its error, on
        // whichever thread writes.
        core::Expected<void> written;
        try {
            written = sink->Write(frame);
        } catch (const std::exception& e) {
            written = ErrorOf(e, "encoding");
        }
        sink_seconds += SecondsSince(t0);
        sink_cpu_seconds += core::ThreadCpuSeconds() - cpu0;
        if (!written) {
            sink_error = written.error();
            pool.Close();
            return false;
        }
        sunk.fetch_add(1, std::memory_order_relaxed);
        return true;
    };
    auto sink_loop = [&] {
        for (int i = 0; i < count; ++i) {
            const auto index = pool.TakeFiled(i);
            if (!index || !write_slot(*index)) return;  // a worker stopped, or the sink failed
            pool.GiveBack(*index);
        }
    };
    // With write_on_render_threads: writes each frame that is next in order and filed, unless
    // another thread is writing (it then writes them); `seen` receives the state to wait past.
    auto write_ready = [&](std::uint64_t* seen) {
        while (const auto claim = pool.ClaimNextToWrite(seen)) {
            if (!write_slot(claim->second)) return;
            pool.Written(claim->second);
        }
    };
    // A free slot for the next frame (nullopt once the pool is closed); with
    // write_on_render_threads the worker writes what is ready meanwhile.
    auto take_free = [&]() -> std::optional<int> {
        if (!options.write_on_render_threads) return pool.TakeFree();
        for (;;) {
            // `seen` is read before the look for a free slot: a slot or a frame that comes in
            // between ends the wait at once.
            std::uint64_t seen = 0;
            write_ready(&seen);
            if (auto index = pool.TryTakeFree()) return index;
            if (pool.closed()) return std::nullopt;
            pool.WaitPast(seen);
        }
    };
    // A worker left without frames to render (its `enter` returned false) writes what the
    // others render, until every frame is written or the run stops.
    auto write_only = [&] {
        for (;;) {
            std::uint64_t seen = 0;
            write_ready(&seen);
            if (pool.closed() || pool.written() >= count) return;
            pool.WaitPast(seen);
        }
    };
    // Worker w renders the next frame not yet taken, until none is left or anyone fails; a
    // failure stops everyone.
    auto render_loop = [&](int w, const RenderFrameFn& render_frame, bool calling_thread) {
        WorkerRecord& record = records[static_cast<std::size_t>(w)];
        while (const auto index = take_free()) {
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
    if (!options.write_on_render_threads) threads.emplace_back(sink_loop);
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
                    if (options.write_on_render_threads) write_only();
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
