// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Loading one actor (an ASF skeleton and optionally an AMC motion, or a BVH, which holds both)
// from disk into runtime data: parse -> validate -> build, with the world scale resolved (metres
// per file length unit: the user's --scale, or 0.0254 / L from the ASF's `:units length L` or
// the unit guessed for the BVH) and the source rate (--source-fps, a BVH's Frame Time, or 120).
#pragma once

#include <optional>
#include <string>

#include "anim/clip.h"
#include "anim/raw_motion.h"
#include "anim/raw_skeleton.h"
#include "anim/skeleton.h"
#include "spec/render_spec.h"

namespace mocap::app {

// What was read from a BVH, beyond the skeleton and motion (for `info`).
struct BvhFacts {
    std::string unit_name;   // the unit guessed (see bvh/bvh_parser.h)
    double rest_height = 0;  // file units
    bool z_up = false;
    bool up_guessed = true;
    double frame_time_s = 0;
    int num_joints = 0;
    int num_end_sites = 0;
    double lowest_m = 0;       // the lowest joint over the clip, as the file puts it (metres)
    double floor_shift_m = 0;  // how far the clip was moved up to stand on the floor (metres)
};

struct LoadedActor {
    std::string asf_path;  // the skeleton's file (.asf or .bvh)
    std::string amc_path;  // the motion's file (the .bvh itself for a BVH); empty: no motion
    anim::RawSkeleton raw;
    anim::Skeleton skeleton;
    std::optional<anim::RawMotion> raw_motion;  // the file's values; set with amc_path
    std::optional<anim::Clip> clip;             // set when amc_path is not empty
    bool scale_from_user = false;  // true when --scale or --body-height overrode the file's units
    std::optional<BvhFacts> bvh;   // set when the skeleton is a BVH
};

// A BVH (`.bvh`, any case) is both skeleton and motion: `motion_path` must then be empty.

core::Expected<LoadedActor> LoadActor(const std::string& asf_path, const std::string& amc_path,
                                      const spec::LoadSpec& options);

}  // namespace mocap::app
