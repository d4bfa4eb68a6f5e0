// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <memory>

#include "anim/body_parts.h"
#include "anim/forward_kinematics.h"
#include "app/commands.h"
#include "spec/flag_reader.h"

namespace mocap::app {
namespace {

std::string DofList(const std::vector<anim::Channel>& dofs) {
    std::string s;
    for (anim::Channel c : dofs) {
        if (!s.empty()) s += ' ';
        s += anim::ToString(c);
    }
    return s.empty() ? "-" : s;
}

// The hands, feet and head found by name (anim/body_parts.h).
void PrintBodyParts(std::FILE* out, const anim::Skeleton& skeleton) {
    std::string found;
    for (const anim::BodyPart part : anim::kBodyParts) {
        const int b = anim::FindBodyPart(skeleton, part);
        found += fmt::format("{}{} {}", found.empty() ? "" : ", ", anim::ToString(part),
                             b < 0 ? "-" : skeleton.bone(b).name);
    }
    fmt::print(out, "  parts     {}\n", found);
}

// A BVH's layout, assumed unit and up axis, and the scale they give.
void PrintBvhUnits(std::FILE* out, const BvhFacts& bvh, double scale, bool scale_from_user) {
    fmt::print(out, "  bvh       {} joint{}, {} End Site{}, Frame Time {:g} s\n", bvh.num_joints,
               bvh.num_joints == 1 ? "" : "s", bvh.num_end_sites, bvh.num_end_sites == 1 ? "" : "s",
               bvh.frame_time_s);
    fmt::print(out, "  up        {} ({})\n", bvh.z_up ? "z (turned to y up)" : "y",
               bvh.up_guessed ? "guessed from the rest pose; --up y|z overrides" : "from --up");
    if (scale_from_user) {
        fmt::print(out,
                   "  units     set by --scale or --body-height (a guess would be {}), angle deg\n",
                   bvh.unit_name);
    } else {
        fmt::print(out,
                   "  units     {} (guessed: the rest pose is {:.4g} file units tall), angle deg\n",
                   bvh.unit_name, bvh.rest_height);
    }
    fmt::print(out, "  scale     {:.6g} m per file unit ({})\n", scale,
               scale_from_user ? "from --scale or --body-height"
                               : "from the guessed unit; --scale or --body-height overrides");
    if (bvh.floor_shift_m != 0) {
        fmt::print(out,
                   "  floor     moved {:+.4f} m so that the lowest joint over the clip is at "
                   "y = 0\n",
                   bvh.floor_shift_m);
    } else {
        fmt::print(out, "  floor     kept: the lowest joint over the clip is at y = {:.4f} m\n",
                   bvh.lowest_m);
    }
}

}  // namespace

core::Expected<void> RunInfo(const InfoOptions& options, std::FILE* out) {
    MOCAP_ASSIGN_OR_RETURN(const LoadedActor& loaded,
                           LoadActor(options.asf_path, options.amc_path, options.load));
    const anim::RawSkeleton& raw = loaded.raw;
    const anim::Skeleton& skeleton = loaded.skeleton;

    int num_dofs = 0;
    for (int b = 0; b < skeleton.num_bones(); ++b) {
        num_dofs += static_cast<int>(skeleton.bone(b).dofs.size());
    }

    fmt::print(out, "skeleton  {}\n", loaded.asf_path);
    if (!raw.name.empty() || !raw.version.empty()) {
        fmt::print(out, "  name      {}{}\n", raw.name.empty() ? "-" : raw.name,
                   raw.version.empty() ? "" : fmt::format("  (version {})", raw.version));
    }
    if (loaded.bvh) {
        PrintBvhUnits(out, *loaded.bvh, skeleton.scale(), loaded.scale_from_user);
    } else {
        fmt::print(out, "  units     length {:g} (1 unit = 1/{:g} inch), angle {}, mass {:g}\n",
                   raw.length_unit, raw.length_unit, raw.angles_in_degrees ? "deg" : "rad",
                   raw.mass_unit);
        fmt::print(out, "  scale     {:.6g} m per file unit ({})\n", skeleton.scale(),
                   loaded.scale_from_user
                       ? "from --scale or --body-height"
                       : fmt::format("0.0254 / {:g}, from :units", raw.length_unit));
    }
    fmt::print(out, "  bones     {} (root + {}), {} dofs\n", skeleton.num_bones(),
               skeleton.num_bones() - 1, num_dofs);
    fmt::print(out, "  height    {:.3f} m standing (rest pose, lowest to highest joint)\n",
               anim::RestHeight(skeleton));
    PrintBodyParts(out, skeleton);
    std::size_t width = 4;
    for (int b = 0; b < skeleton.num_bones(); ++b)
        width = std::max(width, skeleton.bone(b).name.size());
    fmt::print(out, "  {:<{}}  {:<{}}  {:<18} {:>10}\n", "bone", width, "parent", width, "dofs",
               "length m");
    for (int file_index = 0; file_index < skeleton.num_bones(); ++file_index) {
        const int b = skeleton.FromFileIndex(file_index);
        const anim::BoneInfo& info = skeleton.bone(b);
        const int parent = skeleton.parents()[b];
        const std::string parent_name = parent < 0 ? "-" : skeleton.bone(parent).name;
        const std::string length = b == 0 ? "-" : fmt::format("{:.4f}", info.length);
        fmt::print(out, "  {:<{}}  {:<{}}  {:<18} {:>10}\n", info.name, width, parent_name, width,
                   DofList(info.dofs), length);
    }
    if (loaded.clip) {
        const anim::Clip& clip = *loaded.clip;
        fmt::print(out, "motion    {}\n", loaded.amc_path);
        fmt::print(out, "  frames    {}\n", clip.num_frames());
        const bool rate_from_file = loaded.bvh && !options.load.source_fps;
        fmt::print(out, "  duration  {:.4f} s at {:g} fps (source; {})\n", clip.duration(),
                   clip.fps(),
                   options.load.source_fps ? "from --source-fps"
                   : rate_from_file        ? "from the BVH's Frame Time"
                                           : "the AMC stores no rate");
    }
    return {};
}

}  // namespace mocap::app

namespace mocap::app {

Command AddInfoCommand(CLI::App* app) {
    struct Args {
        InfoOptions options;
        std::optional<spec::FlagReader> flags;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app->add_subcommand(
        "info", "Describe a skeleton (bones, dofs, units, height) and a motion");
    cmd->add_option("skeleton", args->options.asf_path, "ASF skeleton file, or a BVH clip")
        ->required();
    cmd->add_option("motion", args->options.amc_path, "AMC motion file (optional; not with a BVH)");
    args->flags.emplace(cmd, spec::kInfoCommand);
    return {cmd, [args]() -> core::Expected<int> {
                MOCAP_ASSIGN_OR_RETURN(const spec::ActorSpec actor, args->flags->ReadActor());
                args->options.load = actor.load;
                MOCAP_TRY(RunInfo(args->options, stdout));
                return 0;
            }};
}

}  // namespace mocap::app
