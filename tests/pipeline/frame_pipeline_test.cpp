// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The frame pipeline on its own, without GL: render functions that fill a slot with its frame's
// number and a sink that checks each frame arrives once, in order, with its own pixels. Every
// shape is run with a sink thread and with the render workers writing
// (PipelineOptions::write_on_render_threads), and with random delays on every side, so that
// the threads meet in many orders.
#include "pipeline/frame_pipeline.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <new>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace mocap::pipeline {
namespace {

// Sleeps a random 0 to `max_us` microseconds (a per-thread generator, seeded by `seed`).
void Jitter(int max_us, unsigned seed) {
    if (max_us <= 0) return;
    thread_local std::mt19937 rng(
        seed ^ static_cast<unsigned>(std::hash<std::thread::id>()(std::this_thread::get_id())));
    std::this_thread::sleep_for(std::chrono::microseconds(rng() % (max_us + 1)));
}

// Frame k as a 4x2 image whose every byte is k % 251.
core::Expected<void> RenderNumber(int k, FrameSlot* slot, int jitter_us, unsigned seed) {
    Jitter(jitter_us, seed);
    slot->rgba.Resize(4, 2);
    std::fill(slot->rgba.data(), slot->rgba.data() + slot->rgba.size_bytes(),
              static_cast<std::uint8_t>(k % 251));
    return {};
}

// Records the frames it gets; fails at frame `fail_at` (if >= 0). Write is never called by two
// threads at once (checked).
class CheckingSink : public io::FrameSink {
  public:
    CheckingSink(int jitter_us, int fail_at) : jitter_us_(jitter_us), fail_at_(fail_at) {}
    core::Expected<void> Write(const io::Frame& frame) override {
        EXPECT_FALSE(busy_.exchange(true)) << "two threads wrote at once";
        Jitter(jitter_us_, 7);
        const std::uint8_t expected = static_cast<std::uint8_t>(frame.number % 251);
        for (int i = 0; i < frame.rgba.width * frame.rgba.height * 4; ++i) {
            if (frame.rgba.pixels[i] != expected) {
                ADD_FAILURE() << "frame " << frame.number << " has another frame's pixels";
                break;
            }
        }
        numbers.push_back(frame.number);
        busy_.store(false);
        if (frame.number == fail_at_) {
            return core::Error(core::ErrorKind::kOutput, "the disk is full");
        }
        if (frame.number == throw_at) throw std::bad_alloc();
        return {};
    }
    core::Expected<void> Finish() override {
        finished = true;
        return {};
    }
    std::uint64_t bytes_written() const override { return 0; }
    std::string Describe() const override { return "checking sink"; }

    std::vector<int> numbers;  // the frames written, in order
    bool finished = false;
    int throw_at = -1;  // Write throws std::bad_alloc at this frame (after recording it)

  private:
    int jitter_us_;
    int fail_at_;
    std::atomic<bool> busy_{false};
};

struct Shape {
    int extra_workers;
    bool write_on_render_threads;
};

std::string Describe(const Shape& shape) {
    return std::to_string(1 + shape.extra_workers) + " render workers, " +
           (shape.write_on_render_threads ? "writing themselves" : "a sink thread");
}

const std::vector<Shape> kShapes = {{0, false}, {1, false}, {2, false}, {1, true}, {2, true}};

// Options for `shape`: extra workers rendering RenderNumber (the first sitting out when
// `sit_out`).
PipelineOptions OptionsFor(const Shape& shape, int jitter_us, bool sit_out = false) {
    PipelineOptions options;
    options.write_on_render_threads = shape.write_on_render_threads;
    for (int w = 0; w < shape.extra_workers; ++w) {
        RenderWorker worker;
        const bool sits_out = sit_out && w == 0;
        worker.enter = [sits_out]() -> core::Expected<bool> { return !sits_out; };
        worker.render = [jitter_us, w](int k, FrameSlot* slot) {
            return RenderNumber(k, slot, jitter_us, 100u + static_cast<unsigned>(w));
        };
        options.extra_workers.push_back(worker);
    }
    return options;
}

TEST(FramePipeline, EveryFrameReachesTheSinkOnceAndInOrderInEveryShape) {
    const int count = 200;
    const auto frame_at = [](int i) { return 3 * i + 5; };  // output frame i is frame 3i + 5
    for (const Shape& shape : kShapes) {
        for (const int jitter_us : {0, 200}) {
            SCOPED_TRACE(Describe(shape) + ", jitter " + std::to_string(jitter_us) + " us");
            CheckingSink sink(jitter_us, -1);
            auto stats = RunFramePipeline(
                count, frame_at,
                [&](int k, FrameSlot* slot) { return RenderNumber(k, slot, jitter_us, 1); }, &sink,
                OptionsFor(shape, jitter_us));
            ASSERT_TRUE(stats) << stats.error().ToString();
            EXPECT_EQ(stats->frames, count);
            EXPECT_TRUE(sink.finished);
            ASSERT_EQ(sink.numbers.size(), static_cast<std::size_t>(count));
            for (int i = 0; i < count; ++i) EXPECT_EQ(sink.numbers[i], frame_at(i));
        }
    }
}

TEST(FramePipeline, AWorkerThatSitsOutLeavesEveryFrameWritten) {
    for (const Shape& shape : {Shape{1, false}, Shape{1, true}, Shape{2, true}}) {
        SCOPED_TRACE(Describe(shape));
        CheckingSink sink(100, -1);
        auto stats = RunFramePipeline(
            120, [](int i) { return i; },
            [](int k, FrameSlot* slot) { return RenderNumber(k, slot, 100, 1); }, &sink,
            OptionsFor(shape, 100, /*sit_out=*/true));
        ASSERT_TRUE(stats) << stats.error().ToString();
        EXPECT_EQ(sink.numbers.size(), 120u);
        EXPECT_TRUE(sink.finished);
    }
}

TEST(FramePipeline, ASinkFailureStopsTheRunWithItsErrorAndNoFinish) {
    for (const Shape& shape : kShapes) {
        for (const int fail_at : {0, 57}) {
            SCOPED_TRACE(Describe(shape) + ", failing at frame " + std::to_string(fail_at));
            CheckingSink sink(50, fail_at);
            auto stats = RunFramePipeline(
                200, [](int i) { return i; },
                [](int k, FrameSlot* slot) { return RenderNumber(k, slot, 50, 1); }, &sink,
                OptionsFor(shape, 50));
            ASSERT_FALSE(stats);
            EXPECT_EQ(stats.error().message(), "the disk is full");
            EXPECT_FALSE(sink.finished);
            EXPECT_EQ(sink.numbers.back(), fail_at);
        }
    }
}

// With the workers writing, the sink runs on whichever of them finds a frame ready, the calling
// thread among them: an exception out of it is still the sink's error, never one that unwinds
// out of the pipeline or one blamed on rendering.
TEST(FramePipeline, AnExceptionOutOfTheSinkIsItsErrorInEveryShape) {
    for (const Shape& shape : kShapes) {
        for (int run = 0; run < 10; ++run) {
            SCOPED_TRACE(Describe(shape) + ", run " + std::to_string(run));
            CheckingSink sink(50, -1);
            sink.throw_at = 10 + run;
            core::Expected<PipelineStats> stats = PipelineStats{};
            EXPECT_NO_THROW(stats = RunFramePipeline(
                                100, [](int i) { return i; },
                                [](int k, FrameSlot* slot) { return RenderNumber(k, slot, 50, 1); },
                                &sink, OptionsFor(shape, 50)));
            ASSERT_FALSE(stats);
            EXPECT_EQ(stats.error().kind(), core::ErrorKind::kOutput);
            EXPECT_EQ(stats.error().message(), "out of memory while encoding (no output was kept)");
            EXPECT_FALSE(sink.finished);
        }
    }
}

TEST(FramePipeline, ARenderFailureStopsTheRunWithTheEarliestFramesError) {
    for (const Shape& shape : kShapes) {
        SCOPED_TRACE(Describe(shape));
        CheckingSink sink(50, -1);
        // Every worker fails from frame 80 on: the error is frame 80's, whoever rendered it.
        const auto render = [](int k, FrameSlot* slot) -> core::Expected<void> {
            if (k >= 80) return core::Error(core::ErrorKind::kInput, "frame " + std::to_string(k));
            return RenderNumber(k, slot, 50, 1);
        };
        PipelineOptions options = OptionsFor(shape, 50);
        for (RenderWorker& worker : options.extra_workers) worker.render = render;
        auto stats = RunFramePipeline(
            200, [](int i) { return i; }, render, &sink, options);
        ASSERT_FALSE(stats);
        EXPECT_EQ(stats.error().message(), "frame 80");
        EXPECT_FALSE(sink.finished);
        EXPECT_LE(sink.numbers.size(), 80u);
    }
}

}  // namespace
}  // namespace mocap::pipeline
