// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Forward kinematics and sampling throughput on the CMU skeleton (31 bones). Reads the reference
// clip shoot.amc from $MOCAP_REFERENCE_DATA or ../shared/mocap, falling back to the project's
// own data/throw.amc. Reports postures per second (items_per_second) on one thread.
//
//   build/bench/fk_benchmark --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "anim/euler_export.h"
#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "anim/time_map.h"

namespace {

using namespace mocap;

struct Loaded {
    anim::Skeleton skeleton;
    anim::Clip clip;
};

std::optional<Loaded> Load(const std::string& asf, const std::string& amc) {
    auto raw = acclaim::ReadAsfFile(asf);
    if (!raw) return std::nullopt;
    auto skeleton = anim::BuildSkeleton(*raw, raw->DefaultScale());
    auto motion = acclaim::ReadAmcFile(amc, *raw);
    if (!skeleton || !motion) return std::nullopt;
    auto clip = anim::BuildClip(*skeleton, *motion);
    if (!clip) return std::nullopt;
    return Loaded{std::move(*skeleton), std::move(*clip)};
}

const Loaded& Data() {
    static const Loaded data = [] {
        const char* env = std::getenv("MOCAP_REFERENCE_DATA");
        const std::string ref = env && *env ? env : MOCAP_REFERENCE_DIR;
        std::optional<Loaded> d = Load(ref + "/skeleton.asf", ref + "/shoot.amc");
        if (d) {
            std::fprintf(stderr, "fk_benchmark: %s/shoot.amc\n", ref.c_str());
        } else {
            d = Load(std::string(MOCAP_DATA_DIR) + "/skeleton.asf",
                     std::string(MOCAP_DATA_DIR) + "/throw.amc");
            std::fprintf(stderr, "fk_benchmark: data/throw.amc (reference clips absent)\n");
        }
        if (!d) {
            std::fprintf(stderr, "fk_benchmark: no clip to load\n");
            std::exit(1);
        }
        std::fprintf(stderr, "fk_benchmark: %d bones, %d frames\n", d->skeleton.num_bones(),
                     d->clip.num_frames());
        return std::move(*d);
    }();
    return data;
}

// FK alone over the clip's frames (the local poses are prepared outside the timed loop).
void BM_ForwardKinematics(benchmark::State& state) {
    const Loaded& d = Data();
    std::vector<anim::LocalPose> poses;
    for (int f = 0; f < d.clip.num_frames(); ++f) {
        poses.emplace_back(d.skeleton);
        d.clip.GetFrame(d.skeleton, f, &poses.back());
    }
    anim::WorldPose world(d.skeleton);
    std::size_t f = 0;
    for (auto _ : state) {
        anim::ForwardKinematics(d.skeleton, poses[f], &world);
        benchmark::DoNotOptimize(world.positions.data());
        if (++f == poses.size()) f = 0;
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["bones"] = d.skeleton.num_bones();
}
BENCHMARK(BM_ForwardKinematics);

// Sampling between frames (slerp per bone) followed by FK: the per-output-frame cost.
void BM_SampleAndForwardKinematics(benchmark::State& state) {
    const Loaded& d = Data();
    anim::LocalPose local(d.skeleton);
    anim::WorldPose world(d.skeleton);
    const double step = 0.37 / d.clip.fps();  // never on a frame time
    double t = 0;
    for (auto _ : state) {
        anim::SampleClip(d.skeleton, d.clip, t, &local);
        anim::ForwardKinematics(d.skeleton, local, &world);
        benchmark::DoNotOptimize(world.positions.data());
        t += step;
        if (t > d.clip.duration()) t = 0;
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SampleAndForwardKinematics);

// Sampling alone (lerp/slerp per bone, two-dof projection), reported as bone-samples per second.
void BM_SampleClip(benchmark::State& state) {
    const Loaded& d = Data();
    anim::LocalPose local(d.skeleton);
    const double step = 0.37 / d.clip.fps();
    double t = 0;
    for (auto _ : state) {
        anim::SampleClip(d.skeleton, d.clip, t, &local);
        benchmark::DoNotOptimize(local.rotations.data());
        t += step;
        if (t > d.clip.duration()) t = 0;
    }
    state.SetItemsProcessed(state.iterations() * d.skeleton.num_bones());
    state.SetLabel("items = bone-samples");
}
BENCHMARK(BM_SampleClip);

// A 10-minute, 120 fps clip (the reference clip tiled to 72000 frames), warped at speed 0.9 to
// 80000 output frames of Euler channel values: the compute of `warp` between parsing and writing.
void BM_WarpTenMinuteClip(benchmark::State& state) {
    const Loaded& d = Data();
    constexpr int kFrames = 10 * 60 * 120;
    anim::RawMotion tiled;
    tiled.layout.offsets.resize(d.skeleton.num_bones());
    int offset = 0;
    for (int file_index = 0; file_index < d.skeleton.num_bones(); ++file_index) {
        tiled.layout.offsets[file_index] = offset;
        offset +=
            static_cast<int>(d.skeleton.bone(d.skeleton.FromFileIndex(file_index)).dofs.size());
    }
    tiled.layout.channels_per_frame = offset;
    tiled.num_frames = kFrames;
    tiled.values.assign(static_cast<std::size_t>(kFrames) * offset, 0.0);
    // Channel values from the clip's frames, via the exporter (the inverse of BuildClip).
    anim::EulerExporter source(d.skeleton, tiled.layout, true);
    anim::LocalPose pose(d.skeleton);
    for (int f = 0; f < d.clip.num_frames(); ++f) {
        d.clip.GetFrame(d.skeleton, f, &pose);
        source.Append(pose);
    }
    const anim::RawMotion one = source.Take();
    for (int f = 0; f < kFrames; ++f) {
        const auto row = one.frame(f % one.num_frames);
        std::copy(row.begin(), row.end(),
                  tiled.values.begin() + static_cast<std::size_t>(f) * offset);
    }
    auto clip = anim::BuildClip(d.skeleton, tiled);
    if (!clip) {
        state.SkipWithError("BuildClip failed");
        return;
    }
    anim::WarpStep speed;
    speed.kind = anim::WarpStep::Kind::kSpeed;
    speed.speed = 0.9;
    auto map = anim::TimeMap::Build({&speed, 1}, clip->duration(), clip->fps(), clip->fps());
    const int out_frames = map->FrameCount(clip->fps());
    for (auto _ : state) {
        anim::EulerExporter exporter(d.skeleton, tiled.layout, true);
        for (int k = 0; k < out_frames; ++k) {
            anim::SampleClip(d.skeleton, *clip, map->Map(k / clip->fps()), &pose);
            exporter.Append(pose);
        }
        benchmark::DoNotOptimize(exporter.Take().values.data());
    }
    state.counters["output_frames"] = out_frames;
    state.SetItemsProcessed(state.iterations() * out_frames);
}
BENCHMARK(BM_WarpTenMinuteClip)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
