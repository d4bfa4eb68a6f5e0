// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

#include "acclaim/amc_writer.h"
#include "acclaim/asf_writer.h"
#include "acclaim/tokenizer.h"
#include "anim/euler_export.h"
#include "anim/sampling.h"
#include "app/commands.h"
#include "bvh/bvh_parser.h"
#include "bvh/bvh_writer.h"
#include "core/file_io.h"
#include "pipeline/interrupt.h"
#include "spec/flag_reader.h"

namespace mocap::app {

namespace {

// The warped motion as AMC for `raw` (the input's ASF, or the one written beside it for a
// BVH), in the input's layout and angle unit; `dofs` is the skeleton whose dof order the values
// follow (the input's, or the ASF's written beside a BVH). With `start_near_input` (the input's
// own dof order) the first frame's angles are chosen near the input's.
core::Expected<void> WriteAmc(const LoadedActor& loaded, const anim::RawSkeleton& raw,
                              const anim::Skeleton& dofs, bool start_near_input,
                              const ResolvedWarp& warp, core::OutputFile& out) {
    const anim::Skeleton& skeleton = loaded.skeleton;
    const anim::Clip& clip = *loaded.clip;
    const anim::RawMotion& input = *loaded.raw_motion;
    // Streamed: each output frame is sampled, converted and written in turn, so memory stays
    // flat however long the warped motion is.
    anim::RawMotion format;  // the input's header, angle unit, layout and bone order
    format.header = input.header;
    if (loaded.bvh) format.header = {":FULLY-SPECIFIED"};  // as CMU's AMC files begin
    format.bone_order = input.bone_order;
    format.layout = input.layout;
    format.angles_in_degrees = input.angles_in_degrees;
    const std::string comments[] = {
        fmt::format("warped by mocap-render: {}; {} frames for {:g} fps (source {} frames at "
                    "{:g} fps)",
                    warp.description, warp.frames, warp.fps, clip.num_frames(), clip.fps())};
    acclaim::AmcWriter writer(raw, format, comments,
                              [&](std::string_view chunk) { out.Write(chunk); });
    anim::EulerExporter exporter(dofs, input.layout, input.angles_in_degrees);
    anim::LocalPose pose(skeleton);
    std::vector<double> row(static_cast<std::size_t>(input.layout.channels_per_frame));
    for (int k = 0; k < warp.frames; ++k) {
        MOCAP_TRY(pipeline::CheckInterrupted(k));
        const double s = warp.map.Map(k / warp.fps);
        anim::SampleClip(skeleton, clip, s, &pose);
        // The first frame's angles are chosen near the input's nearest frame, so an identity
        // warp writes back the input's own angles.
        const int nearest =
            std::clamp(static_cast<int>(std::lround(s * clip.fps())), 0, clip.num_frames() - 1);
        exporter.Convert(
            pose, k == 0 && start_near_input ? input.frame(nearest) : std::span<const double>(),
            row);
        writer.WriteFrame(input.first_frame_number + k, row);
    }
    writer.Finish();
    return {};
}

// The warped motion as BVH (bvh/bvh_writer.h): metres, one joint per bone.
core::Expected<void> WriteBvh(const LoadedActor& loaded, const ResolvedWarp& warp,
                              core::OutputFile& out) {
    const anim::Skeleton& skeleton = loaded.skeleton;
    const anim::Clip& clip = *loaded.clip;
    // A BVH read in keeps its root's name; an ASF's root is `root`.
    bvh::BvhWriter writer(
        skeleton, warp.frames, 1.0 / warp.fps, [&](std::string_view chunk) { out.Write(chunk); },
        loaded.bvh && !loaded.raw.name.empty() ? loaded.raw.name : "root");
    anim::LocalPose pose(skeleton);
    for (int k = 0; k < warp.frames; ++k) {
        MOCAP_TRY(pipeline::CheckInterrupted(k));
        anim::SampleClip(skeleton, clip, warp.map.Map(k / warp.fps), &pose);
        writer.WriteFrame(pose);
    }
    return {};
}

}  // namespace

core::Expected<void> RunWarp(const WarpCommandOptions& options, std::FILE* log) {
    if (options.output_path.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "-o is empty (expected OUT.amc, or '-' for standard output)");
    }
    const std::string& out_path = options.output_path;
    if (core::HasExtension(out_path, ".asf")) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("-o {} names a skeleton file; a motion goes to OUT.amc or "
                                       "OUT.bvh (a BVH written as OUT.amc gets OUT.asf beside it)",
                                       out_path));
    }
    const bool to_bvh = options.bvh_output;
    // A BVH written as AMC gets its skeleton as an ASF beside it: OUT.asf for OUT.amc.
    const bool with_asf = bvh::IsBvhPath(options.asf_path) && !to_bvh;
    const std::string asf_output =
        with_asf ? std::filesystem::path(options.output_path).replace_extension(".asf").string()
                 : std::string();
    if (with_asf && (options.output_path == "-" || asf_output == options.output_path)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("{} is a BVH: as AMC it is written with its skeleton "
                                       "beside it (expected -o OUT.amc, which also writes "
                                       "OUT.asf; found -o {})",
                                       options.asf_path, options.output_path));
    }
    if (options.amc_path.empty() && !bvh::IsBvhPath(options.asf_path)) {
        return core::Error(core::ErrorKind::kUsage,
                           "warp needs SKELETON.asf MOTION.amc (found no motion file)");
    }
    MOCAP_ASSIGN_OR_RETURN(const LoadedActor& loaded,
                           LoadActor(options.asf_path, options.amc_path, options.load));
    const anim::Clip& clip = *loaded.clip;
    MOCAP_ASSIGN_OR_RETURN(const ResolvedWarp warp, ResolveWarp(options.warp, clip, clip.fps()));

    // SIGINT/SIGTERM stop between frames: the temporary file is removed, exit 130.
    const pipeline::InterruptGuard interrupt_guard;
    const std::string inputs[] = {options.asf_path, options.amc_path};
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile out,
                           core::OutputFile::Create(options.output_path, inputs));

    if (to_bvh) {
        MOCAP_TRY(WriteBvh(loaded, warp, out));
    } else if (!with_asf) {
        MOCAP_TRY(
            WriteAmc(loaded, loaded.raw, loaded.skeleton, /*start_near_input=*/true, warp, out));
    } else {
        MOCAP_ASSIGN_OR_RETURN(anim::RawSkeleton named, acclaim::WithAsfNames(loaded.raw));
        const anim::RawSkeleton raw = acclaim::WithDofsInAxisOrder(std::move(named));
        MOCAP_ASSIGN_OR_RETURN(const anim::Skeleton dofs,
                               anim::BuildSkeleton(raw, loaded.skeleton.scale()));
        MOCAP_ASSIGN_OR_RETURN(core::OutputFile asf, core::OutputFile::Create(asf_output, inputs));
        asf.Write(acclaim::WriteAsf(
            raw,
            loaded.scale_from_user ? std::optional<double>(loaded.skeleton.scale()) : std::nullopt,
            fmt::format("converted by mocap-render from {} (BVH: {} per unit{})", options.asf_path,
                        loaded.bvh->unit_name, loaded.bvh->z_up ? ", Z up turned to Y up" : "")));
        MOCAP_TRY(WriteAmc(loaded, raw, dofs, /*start_near_input=*/false, warp, out));
        // Neither is renamed into place until both are written: a failure keeps both targets.
        MOCAP_TRY(out.Flush());
        MOCAP_TRY(asf.Flush());
        MOCAP_TRY(asf.Commit());
    }
    MOCAP_TRY(out.Commit());
    if (!options.load.quiet && log) {
        fmt::print(log, "wrote {}{}: {} frame{}, {:.4f} s at {:g} fps (warp: {})\n",
                   options.output_path, with_asf ? fmt::format(" and {}", asf_output) : "",
                   warp.frames, warp.frames == 1 ? "" : "s", (warp.frames - 1) / warp.fps, warp.fps,
                   warp.description);
        // (A BVH's Frame Time 0.0083333 is 120 fps to 5 digits: no warning for it.)
        if (!to_bvh && std::abs(warp.fps / anim::kDefaultSourceFps - 1) > 1e-4) {
            fmt::print(log,
                       "warning: an AMC stores no frame rate and its readers assume {:g} fps; "
                       "read this one with --source-fps {:g}\n",
                       anim::kDefaultSourceFps, warp.fps);
        }
    }
    return {};
}

}  // namespace mocap::app

namespace mocap::app {

namespace {

// The input clip and the output, as warp and convert take them.
void AddClipArguments(CLI::App* cmd, WarpCommandOptions* options) {
    cmd->add_option("skeleton", options->asf_path, "ASF skeleton file, or a BVH clip")->required();
    cmd->add_option("motion", options->amc_path, "AMC motion file (not with a BVH)");
    cmd->add_option("-o,--output", options->output_path,
                    "Output .amc or .bvh ('-' = standard output; never the input; written to a "
                    "temporary name and renamed when complete). A BVH written as OUT.amc gets "
                    "its skeleton as OUT.asf beside it")
        ->required();
}

// `warp` and `convert`: the clip and -o, `flags`' settings, and BVH output where
// `writes_bvh(-o)` says so.
Command AddClipWriterCommand(CLI::App* app, const char* name, const char* help, spec::Command flags,
                             bool (*writes_bvh)(const std::string& path)) {
    struct Args {
        WarpCommandOptions options;
        std::optional<spec::FlagReader> flags;
    };
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app->add_subcommand(name, help);
    AddClipArguments(cmd, &args->options);
    args->flags.emplace(cmd, flags);
    return {cmd, [args, writes_bvh]() -> core::Expected<int> {
                MOCAP_ASSIGN_OR_RETURN(const spec::ActorSpec actor, args->flags->ReadActor());
                args->options.load = actor.load;
                args->options.warp = actor.warp;  // none for convert, which has no warp flags
                args->options.bvh_output = writes_bvh(args->options.output_path);
                MOCAP_TRY(RunWarp(args->options, stderr));
                return 0;
            }};
}

}  // namespace

Command AddConvertCommand(CLI::App* app) {
    return AddClipWriterCommand(
        app, "convert",
        "Write a clip as BVH (metres, one joint per bone; '-o -' for standard output), or as AMC "
        "when -o ends in .amc (from a BVH, with its ASF beside it); warp with no warp flags",
        spec::kInfoCommand,  // the load flags: --scale, --source-fps, ...
        [](const std::string& out) { return !core::HasExtension(out, ".amc"); });
}

Command AddWarpCommand(CLI::App* app) {
    return AddClipWriterCommand(
        app, "warp",
        "Time-warp a motion and write it as AMC (Euler angles in each bone's order) or BVH",
        spec::kWarpCommand, [](const std::string& out) { return bvh::IsBvhPath(out); });
}

}  // namespace mocap::app
