// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/actor_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "anim/forward_kinematics.h"
#include "bvh/bvh_parser.h"

namespace mocap::app {

namespace {

void PrintWarnings(const anim::RawMotion& motion, const spec::LoadSpec& options) {
    if (options.quiet) return;
    for (const core::Error& w : motion.warnings) fmt::print(stderr, "warning: {}\n", w.ToString());
}

// How far above the floor (a fraction of the rest height) a BVH clip's lowest joint may be and
// still be kept where the file puts it.
constexpr double kFloorTolerance = 0.1;

// The lowest joint height over every frame of the clip (metres).
double LowestJointHeight(const anim::Skeleton& skeleton, const anim::Clip& clip) {
    anim::LocalPose local(skeleton);
    anim::WorldPose world(skeleton);
    double lowest = std::numeric_limits<double>::infinity();
    for (int f = 0; f < clip.num_frames(); ++f) {
        clip.GetFrame(skeleton, f, &local);
        anim::ForwardKinematics(skeleton, local, &world);
        for (const math::Vec3& p : world.positions) lowest = std::min(lowest, p.y());
    }
    return std::isfinite(lowest) ? lowest : 0.0;
}

// Metres per file unit: --body-height scales the rest pose to stand that tall; else --scale,
// else the file's unit.
core::Expected<double> ResolveScale(const anim::RawSkeleton& raw, const std::string& path,
                                    const spec::LoadSpec& options) {
    if (options.scale && options.height) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("--scale {:g} and --body-height {:g} both set the size of "
                                       "{} (expected one of them)",
                                       *options.scale, *options.height, path));
    }
    const double base = options.scale.value_or(raw.DefaultScale());
    if (!options.height) return base;
    MOCAP_ASSIGN_OR_RETURN(const anim::Skeleton probe, anim::BuildSkeleton(raw, base));
    const double height = anim::RestHeight(probe);  // linear in the scale
    if (!(height > 0)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           "the rest pose has no height to scale to --body-height (every joint "
                           "at the same y)");
    }
    return base * *options.height / height;
}

// One warning for a standing height outside 0.3 to 3 m (a unit mistake, most likely), saying
// what would make it 1.75 m. Called once the actor has loaded, so a failing load prints only its
// error.
void WarnIfImplausibleHeight(const anim::Skeleton& skeleton, const std::string& path,
                             const spec::LoadSpec& options) {
    if (options.quiet || options.height) return;
    const double height = anim::RestHeight(skeleton);
    if (height >= 0.3 && height <= 3.0) return;
    const double scale = skeleton.scale();
    fmt::print(stderr,
               "warning: {}: the skeleton stands {:.3g} m tall (rest pose) at {:.6g} m per file "
               "unit, outside 0.3 to 3 m (check its units): --scale {:.6g} or --body-height 1.75 "
               "makes it 1.75 m\n",
               path, height, scale, height > 0 ? scale * 1.75 / height : scale);
}

core::Expected<LoadedActor> LoadBvh(const std::string& path, const std::string& motion_path,
                                    const spec::LoadSpec& options) {
    if (!motion_path.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("{} is a BVH, which holds its own motion (expected no "
                                       "motion file after it, found {})",
                                       path, motion_path));
    }
    MOCAP_ASSIGN_OR_RETURN(bvh::BvhClip file, bvh::ReadBvhFile(path, options.up));
    MOCAP_ASSIGN_OR_RETURN(const double scale, ResolveScale(file.skeleton, path, options));
    const double fps = options.source_fps.value_or(1.0 / file.frame_time_s);
    MOCAP_ASSIGN_OR_RETURN(anim::Skeleton first, anim::BuildSkeleton(file.skeleton, scale));
    MOCAP_ASSIGN_OR_RETURN(anim::Clip clip, anim::BuildClip(first, file.motion, fps));
    // A BVH states no floor: a clip whose lowest joint over the whole clip is below y = 0, or
    // more than a tenth of the body's height above it (an origin at the hips, say), is moved to
    // touch it; one that stands a little above it (as ours, written from ASF/AMC) is kept.
    const double lowest_m = LowestJointHeight(first, clip);
    const bool floating = lowest_m > kFloorTolerance * anim::RestHeight(first);
    const double shift_m = lowest_m < 0 || floating ? -lowest_m : 0.0;
    file.skeleton.root_position.y() += shift_m / scale;
    MOCAP_ASSIGN_OR_RETURN(anim::Skeleton skeleton, anim::BuildSkeleton(file.skeleton, scale));
    // (The clip does not hold the root's rest position: it stays valid for the moved skeleton.)
    PrintWarnings(file.motion, options);
    WarnIfImplausibleHeight(skeleton, path, options);
    const BvhFacts facts{file.unit_name,     file.rest_height,  file.z_up,
                         file.up_guessed,    file.frame_time_s, file.num_joints,
                         file.num_end_sites, lowest_m,          shift_m};
    return LoadedActor{path,
                       path,
                       std::move(file.skeleton),
                       std::move(skeleton),
                       std::move(file.motion),
                       std::move(clip),
                       options.scale.has_value() || options.height.has_value(),
                       facts};
}

}  // namespace

core::Expected<LoadedActor> LoadActor(const std::string& asf_path, const std::string& amc_path,
                                      const spec::LoadSpec& options) {
    if (bvh::IsBvhPath(asf_path)) return LoadBvh(asf_path, amc_path, options);
    if (bvh::IsBvhPath(amc_path)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("{} is a BVH, which holds its own skeleton (expected it "
                                       "alone, without {})",
                                       amc_path, asf_path));
    }
    MOCAP_ASSIGN_OR_RETURN(anim::RawSkeleton raw, acclaim::ReadAsfFile(asf_path));
    MOCAP_ASSIGN_OR_RETURN(const double scale, ResolveScale(raw, asf_path, options));
    MOCAP_ASSIGN_OR_RETURN(anim::Skeleton skeleton, anim::BuildSkeleton(raw, scale));
    std::optional<anim::RawMotion> raw_motion;
    std::optional<anim::Clip> clip;
    if (!amc_path.empty()) {
        MOCAP_ASSIGN_OR_RETURN(anim::RawMotion motion, acclaim::ReadAmcFile(amc_path, raw));
        PrintWarnings(motion, options);
        MOCAP_ASSIGN_OR_RETURN(
            anim::Clip built,
            anim::BuildClip(skeleton, motion,
                            options.source_fps.value_or(anim::kDefaultSourceFps)));
        clip.emplace(std::move(built));
        raw_motion.emplace(std::move(motion));
    }
    WarnIfImplausibleHeight(skeleton, asf_path, options);
    return LoadedActor{asf_path,
                       amc_path,
                       std::move(raw),
                       std::move(skeleton),
                       std::move(raw_motion),
                       std::move(clip),
                       options.scale.has_value() || options.height.has_value(),
                       std::nullopt};
}

}  // namespace mocap::app
