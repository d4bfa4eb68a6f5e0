// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/exit_code.h"
#include "io/image_compare.h"
#include "video/muxer.h"

namespace mocap::app {

core::Expected<int> RunCompare(const CompareCommandOptions& options, std::FILE* out) {
    for (const std::string& input : {options.a_path, options.b_path}) {
        if (video::IsVideoPath(input)) {
            // OpenImageIO would read a video's first frame alone and say PASS for the rest.
            return core::Error(core::ErrorKind::kUsage,
                               fmt::format("compare takes two images; '{}' is a video (expected "
                                           "images: render the frames to compare with --frame K "
                                           "or a frame pattern)",
                                           input));
        }
    }
    if (!options.diff_path.empty()) {
        std::error_code ec;
        for (const std::string& input : {options.a_path, options.b_path}) {
            if (std::filesystem::equivalent(options.diff_path, input, ec)) {
                return core::Error(core::ErrorKind::kOutput, core::FileLoc{options.diff_path, 0, 0},
                                   fmt::format("output is the same file as the input '{}' "
                                               "(expected a different --diff path)",
                                               input));
            }
        }
    }
    io::CompareThresholds t;
    t.fail = options.fail;
    t.fail_percent = options.fail_percent;
    t.hard_fail = options.hard_fail;
    MOCAP_ASSIGN_OR_RETURN(const io::CompareResult& r,
                           io::CompareImageFiles(options.a_path, options.b_path, t));
    fmt::print(out, "Comparing \"{}\" and \"{}\"\n", options.a_path, options.b_path);
    if (!r.same_size) {
        fmt::print(out, "  images differ in size or channels\nFAILURE\n");
        return static_cast<int>(ExitCode::kDifferentSize);
    }
    static const char* kChannels = "RGBA";
    fmt::print(out, "  Mean error = {:.6g}\n  RMS error = {:.6g}\n  Peak SNR = {:.6g}\n",
               r.mean_error, r.rms_error, r.psnr);
    fmt::print(out, "  Max error  = {:.6g} @ ({}, {}, {})\n", r.max_error, r.max_x, r.max_y,
               kChannels[std::clamp(r.max_channel, 0, 3)]);
    fmt::print(out, "  {} pixels ({:.4g}%) over {:g}\n", r.failing_pixels, r.failing_percent,
               options.fail);
    if (!options.diff_path.empty()) {
        MOCAP_TRY(io::WriteDiffImage(options.a_path, options.b_path, options.diff_path));
    }
    fmt::print(out, "{}\n", r.passed ? "PASS" : "FAILURE");
    return static_cast<int>(r.passed ? ExitCode::kOk : ExitCode::kDiffer);
}

}  // namespace mocap::app

namespace mocap::app {

Command AddCompareCommand(CLI::App* app) {
    auto options = std::make_shared<CompareCommandOptions>();
    CLI::App* cmd = app->add_subcommand(
        "compare", "Compare two images (idiff-style); exit 0 same, 1 differ, 6 different size");
    cmd->add_option("a", options->a_path, "First image")->required();
    cmd->add_option("b", options->b_path, "Second image")->required();
    cmd->add_option("--fail", options->fail, "Per-channel error (0..1) above which a pixel fails")
        ->capture_default_str();
    cmd->add_option("--failpercent", options->fail_percent, "Percentage of failing pixels allowed")
        ->capture_default_str();
    cmd->add_option("--hardfail", options->hard_fail, "Largest per-channel error allowed anywhere")
        ->capture_default_str();
    cmd->add_option("--diff", options->diff_path, "Write |a - b| x 4 to this image");
    return {cmd, [options] { return RunCompare(*options, stdout); }};
}

}  // namespace mocap::app
