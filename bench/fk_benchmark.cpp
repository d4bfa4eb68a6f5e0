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
#include "anim/forward_kinematics.h"
#include "anim/sampling.h"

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

}  // namespace

BENCHMARK_MAIN();
