// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include "app/commands.h"
#include "video/concat.h"
#include "video/ffmpeg_log.h"

namespace mocap::app {

core::Expected<void> RunConcat(const ConcatCommandOptions& options, std::FILE* log) {
    video::ConfigureFfmpegLog(false);
    auto summary = video::ConcatVideos(options.parts, options.output_path);
    if (!summary) return summary.error();
    if (!options.quiet && log) {
        fmt::print(log, "joined {} part{} ({} frames, {} bytes) into {}\n", options.parts.size(),
                   options.parts.size() == 1 ? "" : "s", summary->frames, summary->bytes,
                   options.output_path);
    }
    return {};
}

}  // namespace mocap::app
