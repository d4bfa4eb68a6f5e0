// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/render_sinks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/file_io.h"
#include "io/contact_sheet_sink.h"
#include "io/image_file.h"
#include "io/image_sequence_sink.h"
#include "video/muxer.h"
#include "video/video_sink.h"

namespace mocap::app {

std::vector<std::string> RenderInputs(const spec::RenderSpec& spec) {
    std::vector<std::string> inputs;
    for (const spec::ActorSpec& a : spec.actors) {
        inputs.push_back(a.skeleton_path);
        inputs.push_back(a.motion_path);
    }
    if (!spec.sky.image.empty()) inputs.push_back(spec.sky.image);
    if (!spec.floor.image.empty()) inputs.push_back(spec.floor.image);
    inputs.insert(inputs.end(), spec.scene_files.begin(), spec.scene_files.end());
    return inputs;
}

core::Expected<std::unique_ptr<io::FrameSink>> OpenSink(const spec::RenderSpec& options, double fps,
                                                        int frame_count) {
    const std::string& path = options.output.path;
    const std::vector<std::string> inputs = RenderInputs(options);
    if (video::IsVideoPath(path)) {
        video::VideoSettings settings = options.video;
        settings.width = options.output.width;
        settings.height = options.output.height;
        settings.fps = fps;
        MOCAP_ASSIGN_OR_RETURN(auto sink, video::VideoSink::Open(path, settings, inputs));
        return std::unique_ptr<io::FrameSink>(std::move(sink));
    }
    MOCAP_ASSIGN_OR_RETURN(io::FramePattern pattern, io::FramePattern::Parse(path));
    MOCAP_ASSIGN_OR_RETURN(const bool writable, io::CanWrite(path));
    if (!writable) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}': unknown format (expected a video .mp4, "
                                       ".mkv, .mov, .webm or images .png, .jpg, .tif, .exr)",
                                       path));
    }
    if (!pattern.has_pattern() && frame_count != 1) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}' names one file but {} frames would be "
                                       "rendered (use a frame pattern such as frames/%04d.png, "
                                       "a video such as out.mp4, or --frame K)",
                                       path, frame_count));
    }
    namespace fs = std::filesystem;
    const fs::path first(pattern.Path(0));
    const fs::path dir = first.has_parent_path() ? first.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{path, 0, 0},
                           fmt::format("directory '{}' does not exist", dir.string()));
    }
    return std::unique_ptr<io::FrameSink>(new io::ImageSequenceSink(std::move(pattern), inputs));
}

core::Expected<std::unique_ptr<io::FrameSink>> OpenContactSheet(const spec::RenderSpec& options,
                                                                const scene::Stage& stage,
                                                                const spec::FrameRange& range,
                                                                std::vector<int>* picks) {
    int columns = 0, rows = 0;
    if (!options.output.at_s.empty()) {
        for (double t : options.output.at_s) {
            const int k = static_cast<int>(std::lround(t * stage.fps()));
            if (!(t >= 0) || k >= stage.frames()) {
                return core::Error(core::ErrorKind::kUsage,
                                   fmt::format("at {} s is outside the output (0 to {:.3f} s)", t,
                                               (stage.frames() - 1) / stage.fps()));
            }
            picks->push_back(k);
        }
        const int n = static_cast<int>(picks->size());
        columns =
            options.output.contact_sheet ? options.output.contact_sheet->first : std::min(n, 4);
        rows = options.output.contact_sheet ? options.output.contact_sheet->second
                                            : (n + columns - 1) / columns;
        if (columns * rows < n) {
            return core::Error(
                core::ErrorKind::kUsage,
                fmt::format("at names {} times but the sheet has {} tiles", n, columns * rows));
        }
    } else {
        columns = options.output.contact_sheet->first;
        rows = options.output.contact_sheet->second;
        const int n = columns * rows;
        const int span = range.end - 1 - range.begin;
        for (int i = 0; i < n; ++i) {
            picks->push_back(
                range.begin +
                (n == 1 ? 0 : static_cast<int>(std::lround(double(i) * span / (n - 1)))));
        }
    }
    if (video::IsVideoPath(options.output.path) ||
        options.output.path.find('%') != std::string::npos ||
        options.output.path.find('#') != std::string::npos) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}': a contact sheet is one image (expected a "
                                       "path such as sheet.png)",
                                       options.output.path));
    }
    std::vector<std::string> captions;
    for (int k : *picks) {
        captions.push_back(fmt::format("frame {}   {:.2f} s   source {:.3f} s", k, k / stage.fps(),
                                       stage.SourceTime(0, k)));
    }
    MOCAP_TRY(core::CheckOutputPath(options.output.path, RenderInputs(options)));
    MOCAP_ASSIGN_OR_RETURN(auto sheet, io::ContactSheetSink::Create(
                                           options.output.path, columns, rows, options.output.width,
                                           options.output.height, std::move(captions)));
    return std::unique_ptr<io::FrameSink>(std::move(sheet));
}

}  // namespace mocap::app
