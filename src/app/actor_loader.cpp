// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/actor_loader.h"

#include <fmt/format.h>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"

namespace mocap::app {

core::Expected<LoadedActor> LoadActor(const std::string& asf_path, const std::string& amc_path,
                                      const spec::LoadSpec& options) {
    MOCAP_ASSIGN_OR_RETURN(anim::RawSkeleton raw, acclaim::ReadAsfFile(asf_path));
    const double scale = options.scale.value_or(raw.DefaultScale());
    MOCAP_ASSIGN_OR_RETURN(anim::Skeleton skeleton, anim::BuildSkeleton(raw, scale));
    std::optional<anim::RawMotion> raw_motion;
    std::optional<anim::Clip> clip;
    if (!amc_path.empty()) {
        MOCAP_ASSIGN_OR_RETURN(anim::RawMotion motion, acclaim::ReadAmcFile(amc_path, raw));
        if (!options.quiet) {
            for (const core::Error& w : motion.warnings) {
                fmt::print(stderr, "warning: {}\n", w.ToString());
            }
        }
        MOCAP_ASSIGN_OR_RETURN(anim::Clip built,
                               anim::BuildClip(skeleton, motion, options.source_fps));
        clip.emplace(std::move(built));
        raw_motion.emplace(std::move(motion));
    }
    return LoadedActor{asf_path,
                       amc_path,
                       std::move(raw),
                       std::move(skeleton),
                       std::move(raw_motion),
                       std::move(clip),
                       options.scale.has_value()};
}

}  // namespace mocap::app
