// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target: any bytes as an AMC for the project's demo skeleton; a motion that parses is
// built into a clip, sampled between frames, put through FK and exported back to Euler angles.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "anim/euler_export.h"
#include "anim/forward_kinematics.h"
#include "anim/sampling.h"

namespace {

struct Fixture {
    mocap::anim::RawSkeleton raw;
    mocap::anim::Skeleton skeleton;
};

const Fixture& GetFixture() {
    static const Fixture fixture = [] {
        auto raw = mocap::acclaim::ReadAsfFile(MOCAP_DATA_DIR "/skeleton.asf");
        if (!raw) std::abort();
        auto skeleton = mocap::anim::BuildSkeleton(*raw, raw->DefaultScale());
        if (!skeleton) std::abort();
        return Fixture{std::move(*raw), std::move(*skeleton)};
    }();
    return fixture;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const Fixture& f = GetFixture();
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto motion = mocap::acclaim::ParseAmc(text, "fuzz.amc", f.raw);
    if (!motion) return 0;
    auto clip = mocap::anim::BuildClip(f.skeleton, *motion);
    if (!clip) return 0;
    mocap::anim::LocalPose local(f.skeleton);
    mocap::anim::WorldPose world(f.skeleton);
    mocap::anim::EulerExporter exporter(f.skeleton, motion->layout, motion->angles_in_degrees);
    for (double t : {0.0, 0.37 * clip->duration(), clip->duration()}) {
        mocap::anim::SampleClip(f.skeleton, *clip, t, &local);
        mocap::anim::ForwardKinematics(f.skeleton, local, &world);
        exporter.Append(local);
    }
    return 0;
}
