// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Loading one actor (an ASF skeleton and optionally an AMC motion) from disk into runtime data:
// parse -> validate -> build, with the world scale resolved (metres per file length unit: the
// user's --scale, or 0.0254 / L from the file's `:units length L`).
#pragma once

#include <optional>
#include <string>

#include "anim/clip.h"
#include "anim/raw_motion.h"
#include "anim/raw_skeleton.h"
#include "anim/skeleton.h"
#include "spec/render_spec.h"

namespace mocap::app {

struct LoadedActor {
    std::string asf_path;
    std::string amc_path;  // empty when no motion was loaded
    anim::RawSkeleton raw;
    anim::Skeleton skeleton;
    std::optional<anim::RawMotion> raw_motion;  // the file's values; set with amc_path
    std::optional<anim::Clip> clip;             // set when amc_path is not empty
    bool scale_from_user = false;               // true when --scale overrode the file's units
};

core::Expected<LoadedActor> LoadActor(const std::string& asf_path, const std::string& amc_path,
                                      const spec::LoadSpec& options);

}  // namespace mocap::app
