// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target: any bytes as a BVH, read with each up axis (automatic, Y, Z). A clip that
// parses is built into a skeleton (at its guessed unit) and a clip (at 1 / Frame Time), and its
// first, middle and last frames go through FK. Invariants: every failure is an Error located in
// the file (kInput, "fuzz.bvh", line >= 1, column >= 1), as the reader promises; a clip that
// parses has consistent facts (frame time, axes, one row of values per frame); every position
// and orientation FK gives is finite. A violation aborts (a finding).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "anim/clip.h"
#include "anim/forward_kinematics.h"
#include "anim/skeleton.h"
#include "bvh/bvh_parser.h"

namespace {

constexpr const char* kFile = "fuzz.bvh";

const char* AxisName(mocap::bvh::UpAxis up) {
    switch (up) {
        case mocap::bvh::UpAxis::kAuto:
            return "auto";
        case mocap::bvh::UpAxis::kY:
            return "y";
        case mocap::bvh::UpAxis::kZ:
            return "z";
    }
    return "?";
}

[[noreturn]] void Finding(mocap::bvh::UpAxis up, const std::string& what) {
    std::fprintf(stderr, "bvh_fuzz (up = %s): %s\n", AxisName(up), what.c_str());
    std::abort();
}

// An error of `stage` must be an input error located in the file.
void ExpectLocated(mocap::bvh::UpAxis up, const mocap::core::Error& e, const char* stage) {
    const mocap::core::FileLoc& loc = e.loc();
    if (e.kind() != mocap::core::ErrorKind::kInput || !e.has_loc() || loc.file != kFile ||
        loc.line < 1 || loc.column < 1) {
        Finding(up, std::string(stage) +
                        " failed with an error that is not an input error at "
                        "fuzz.bvh:LINE:COL: " +
                        e.ToString());
    }
}

void Check(std::string_view text, mocap::bvh::UpAxis up) {
    namespace anim = mocap::anim;
    auto clip = mocap::bvh::ParseBvh(text, kFile, up);
    if (!clip) {
        ExpectLocated(up, clip.error(), "ParseBvh");
        return;
    }
    if (!(clip->frame_time_s >= 1e-5 && clip->frame_time_s <= 1e3)) {
        Finding(up, "Frame Time " + std::to_string(clip->frame_time_s) + " was accepted");
    }
    if (up != mocap::bvh::UpAxis::kAuto &&
        (clip->up_guessed || clip->z_up != (up == mocap::bvh::UpAxis::kZ))) {
        Finding(up, "the up axis given was not the one used");
    }
    const anim::RawMotion& motion = clip->motion;
    if (motion.num_frames < 1 ||
        motion.values.size() != static_cast<std::size_t>(motion.num_frames) *
                                    static_cast<std::size_t>(motion.layout.channels_per_frame)) {
        Finding(up, "the motion's values are not one row per frame");
    }
    for (const mocap::core::Error& w : motion.warnings) ExpectLocated(up, w, "a warning");
    auto skeleton = anim::BuildSkeleton(clip->skeleton, clip->skeleton.DefaultScale());
    if (!skeleton) {
        ExpectLocated(up, skeleton.error(), "BuildSkeleton");
        return;
    }
    auto built = anim::BuildClip(*skeleton, motion, 1.0 / clip->frame_time_s);
    if (!built) {
        ExpectLocated(up, built.error(), "BuildClip");
        return;
    }
    anim::LocalPose local(*skeleton);
    anim::WorldPose world(*skeleton);
    const int last = built->num_frames() - 1;
    for (int f : {0, last / 2, last}) {
        built->GetFrame(*skeleton, f, &local);
        anim::ForwardKinematics(*skeleton, local, &world);
        for (int b = 0; b < skeleton->num_bones(); ++b) {
            if (!world.positions[b].allFinite() || !world.orientations[b].coeffs().allFinite()) {
                Finding(up, "frame " + std::to_string(f) + ": bone '" + skeleton->bone(b).name +
                                "' is not finite");
            }
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    for (auto up : {mocap::bvh::UpAxis::kAuto, mocap::bvh::UpAxis::kY, mocap::bvh::UpAxis::kZ}) {
        Check(text, up);
    }
    return 0;
}
