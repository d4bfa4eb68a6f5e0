// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "app/commands.h"
#include "video/concat.h"
#include "video/ffmpeg_log.h"

namespace mocap::app {

core::Expected<void> RunConcat(const ConcatCommandOptions& options, std::FILE* log) {
    video::ConfigureFfmpegLog(false);
    MOCAP_ASSIGN_OR_RETURN(const auto summary,
                           video::ConcatVideos(options.parts, options.output_path));
    if (!options.quiet && log) {
        fmt::print(log, "joined {} part{} ({} frames, {} bytes) into {}\n", options.parts.size(),
                   options.parts.size() == 1 ? "" : "s", summary.frames, summary.bytes,
                   options.output_path);
    }
    return {};
}

}  // namespace mocap::app

namespace mocap::app {

Command AddConcatCommand(CLI::App* app) {
    auto options = std::make_shared<ConcatCommandOptions>();
    CLI::App* cmd = app->add_subcommand(
        "concat",
        "Join videos rendered with the same settings (e.g. --frames parts) without re-encoding");
    cmd->add_option("parts", options->parts, "Video files, in order")->required();
    cmd->add_option("-o,--output", options->output_path, "Output video")->required();
    cmd->add_flag("-q,--quiet", options->quiet, "Do not print the summary line");
    return {cmd, [options]() -> core::Expected<int> {
                MOCAP_TRY(RunConcat(*options, stderr));
                return 0;
            }};
}

}  // namespace mocap::app
