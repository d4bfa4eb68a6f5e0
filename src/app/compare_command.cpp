// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `compare A B`: two images, two image sequences or two videos (or a mix), frame by frame; see
// compare/comparison.h. Prints idiff-style statistics (for two images, idiff's own layout) and
// writes the reports asked for; the exit code says same, warn, differ or size.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/exit_code.h"
#include "compare/report_files.h"
#include "io/image_compare.h"
#include "io/image_file.h"
#include "pipeline/interrupt.h"

namespace mocap::app {
namespace {

void PrintImagePair(std::FILE* out, const compare::FrameResult& f, double fail) {
    static const char* kChannels = "RGBA";
    const io::CompareResult& r = *f.pixels;
    fmt::print(out, "  Mean error = {:.6g}\n  RMS error = {:.6g}\n  Peak SNR = {:.6g}\n",
               r.mean_error, r.rms_error, r.psnr);
    fmt::print(out, "  Max error  = {:.6g} @ ({}, {}, {})\n", r.max_error, r.max_x, r.max_y,
               kChannels[std::clamp(r.max_channel, 0, 3)]);
    fmt::print(out, "  {} pixels ({:.4g}%) over {:g}\n", r.failing_pixels, r.failing_percent, fail);
    if (f.scores) {
        fmt::print(
            out, "{}  PSNR = {:.2f} dB (FFmpeg psnr)\n",
            std::isfinite(f.scores->ssim)
                ? fmt::format("  SSIM = {:.6f} ({:.3f} dB)\n", f.scores->ssim, f.scores->ssim_db)
                : fmt::format("  SSIM = n/a (pictures under {0}x{0})\n", compare::kMinSsimSide),
            f.scores->psnr_db);
    }
    if (!f.why.empty()) fmt::print(out, "  {}: {}\n", compare::StatusName(f.status), f.why);
}

std::string Frames(std::size_t n) { return fmt::format("{} frame{}", n, n == 1 ? "" : "s"); }

void PrintSequence(std::FILE* out, const compare::Comparison& c) {
    for (const compare::FrameResult& f : c.frames) {
        if (f.status == compare::FrameStatus::kPass) continue;
        fmt::print(out, "  {}: {}: {}\n", f.Label(), compare::StatusName(f.status), f.why);
    }
    std::string counts;
    for (compare::FrameStatus s :
         {compare::FrameStatus::kPass, compare::FrameStatus::kWarn, compare::FrameStatus::kFail,
          compare::FrameStatus::kTime, compare::FrameStatus::kMissing, compare::FrameStatus::kExtra,
          compare::FrameStatus::kSize}) {
        if (const int n = c.Count(s)) {
            counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, StatusName(s));
        }
    }
    fmt::print(out, "  {}: {}\n", Frames(c.frames.size()), counts);
    const compare::ScoreSummary s = compare::Summarise(c);
    if (s.scored > 0) {
        if (s.ssim_scored > 0) {
            fmt::print(out, "  SSIM mean {:.6f}, lowest {:.6f} ({})\n", s.ssim_mean, s.ssim_low,
                       c.frames[s.ssim_low_frame].Label());
        }
        fmt::print(out, "  PSNR overall {:.2f} dB, lowest {:.2f} dB ({})\n", s.psnr_overall_db,
                   s.psnr_low_db, c.frames[s.psnr_low_frame].Label());
    }
}

bool IsImagePair(const compare::Comparison& c) {
    return c.a.kind == compare::InputKind::kImage && c.b.kind == compare::InputKind::kImage;
}

core::Expected<void> CheckDiffPath(const CompareCommandOptions& options) {
    if (options.diff_path.empty()) return {};
    std::error_code ec;
    for (const std::string& input : {options.a_path, options.b_path}) {
        if (std::filesystem::equivalent(options.diff_path, input, ec)) {
            return core::Error(core::ErrorKind::kOutput, core::FileLoc{options.diff_path, 0, 0},
                               fmt::format("output is the same file as the input '{}' "
                                           "(expected a different --diff path)",
                                           input));
        }
    }
    MOCAP_ASSIGN_OR_RETURN(const bool writable, io::CanWrite(options.diff_path));
    if (!writable) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("--diff {}: no image format for its extension (expected "
                                       ".png, .tif, .exr, .jpg ...)",
                                       options.diff_path));
    }
    return core::CheckOutputPath(options.diff_path, {});
}

}  // namespace

int ExitCodeOf(compare::FrameStatus status) {
    switch (status) {
        case compare::FrameStatus::kPass:
            return static_cast<int>(ExitCode::kOk);
        case compare::FrameStatus::kWarn:
            return static_cast<int>(ExitCode::kWarn);
        case compare::FrameStatus::kSize:
            return static_cast<int>(ExitCode::kDifferentSize);
        default:
            return static_cast<int>(ExitCode::kDiffer);
    }
}

core::Expected<int> RunCompare(const CompareCommandOptions& options, std::FILE* out) {
    pipeline::InterruptGuard interrupt_guard;  // a signal stops it between frames, no report left
    MOCAP_TRY(CheckDiffPath(options));
    MOCAP_ASSIGN_OR_RETURN(const compare::CompareInput a,
                           compare::ResolveCompareInput(options.a_path));
    MOCAP_ASSIGN_OR_RETURN(const compare::CompareInput b,
                           compare::ResolveCompareInput(options.b_path));
    const bool images =
        a.kind == compare::InputKind::kImage && b.kind == compare::InputKind::kImage;
    if (!options.diff_path.empty() && !images) {
        return core::Error(core::ErrorKind::kUsage,
                           "--diff writes one image, for two images (expected --html DIR for "
                           "sequences and videos: it shows each failing frame's difference)");
    }
    std::vector<std::string> inputs = {options.a_path, options.b_path};
    for (const compare::CompareInput* side : {&a, &b}) {
        for (const compare::FrameFile& f : side->files) inputs.push_back(f.path);
    }
    MOCAP_ASSIGN_OR_RETURN(compare::ReportFiles reports,
                           compare::ReportFiles::Open(options.reports, inputs));
    MOCAP_ASSIGN_OR_RETURN(compare::Comparison c,
                           compare::Compare(a, b, options.thresholds.Resolve(), reports.Keeper(0)));
    std::FILE* text = reports.on_stdout() ? nullptr : out;
    if (text) {
        fmt::print(text, "Comparing \"{}\" and \"{}\"{}\n", options.a_path, options.b_path,
                   images ? ""
                          : fmt::format(" ({} and {})", compare::InputKindName(a.kind),
                                        compare::InputKindName(b.kind)));
        if (IsImagePair(c) && c.frames.size() == 1 && c.frames[0].pixels) {
            PrintImagePair(text, c.frames[0], c.options.pixels.fail);
        } else if (IsImagePair(c) && c.frames.size() == 1) {
            fmt::print(text, "  images differ in size or channels ({})\n", c.frames[0].why);
        } else {
            PrintSequence(text, c);
        }
    }
    if (!options.diff_path.empty() && c.status != compare::FrameStatus::kSize) {
        MOCAP_TRY(io::WriteDiffImage(options.a_path, options.b_path, options.diff_path));
    }
    const compare::ReportEntry entry{fmt::format("{} vs {}", options.a_path, options.b_path),
                                     std::move(c), ""};
    MOCAP_TRY(reports.Write(std::span(&entry, 1)));
    if (text) fmt::print(text, "{}\n", compare::Verdict(entry.comparison.status));
    return ExitCodeOf(entry.comparison.status);
}

// CLI::Range lets NaN through (every comparison with it is false): a number in [low, high].
CLI::Validator NumberIn(double low, double high) {
    return CLI::Validator(
        [low, high](std::string& text) -> std::string {
            double v = 0;
            if (!CLI::detail::lexical_cast(text, v) || !(v >= low && v <= high)) {
                return fmt::format("Value {} is not a number from {:g} to {:g}", text, low, high);
            }
            return {};
        },
        fmt::format("FLOAT in [{:g} - {:g}]", low, high));
}

// An output path: not empty (an empty one would silently mean "none").
const CLI::Validator kPath(
    [](std::string& text) { return text.empty() ? std::string("expected a path, not ''") : ""; },
    "PATH");

void AddThresholdOptions(CLI::App* cmd, compare::ThresholdSettings* t) {
    CLI::Option_group* g =
        cmd->add_option_group("Thresholds", "When a frame passes, warns or fails");
    g->add_option("--fail", t->fail,
                  "Per-channel error (0..1) above which a pixel fails (default 0.004)")
        ->check(NumberIn(0, 1));
    g->add_option("--failpercent", t->fail_percent,
                  "Percentage of failing pixels allowed (default 0)")
        ->check(NumberIn(0, 100));
    g->add_option("--hardfail", t->hard_fail,
                  "Largest per-channel error allowed anywhere (default 1)")
        ->check(NumberIn(0, 1));
    g->add_option("--warn", t->warn,
                  "Per-channel error above which a pixel warns (default: --fail)")
        ->check(NumberIn(0, 1));
    g->add_option("--warnpercent", t->warn_percent,
                  "Percentage of warning pixels allowed (default: --failpercent)")
        ->check(NumberIn(0, 100));
    g->add_option("--hardwarn", t->hard_warn,
                  "Per-channel error that warns anywhere (default: --hardfail)")
        ->check(NumberIn(0, 1));
    g->add_option("--min-ssim", t->min_ssim,
                  "A frame whose SSIM (FFmpeg ssim, 0..1) is lower fails")
        ->check(NumberIn(0, 1));
    g->add_option("--min-psnr", t->min_psnr_db,
                  "A frame whose PSNR (FFmpeg psnr, dB) is lower fails")
        ->check(NumberIn(0, 1000));
}

void AddReportOptions(CLI::App* cmd, compare::ReportPaths* reports) {
    CLI::Option_group* g = cmd->add_option_group("Reports", "Files the comparison writes");
    g->add_option("--json", reports->json,
                  "Write every frame's figures as JSON to this file ('-': standard output, "
                  "instead of the text)")
        ->check(kPath);
    g->add_option("--junit", reports->junit, "Write a JUnit XML report (a test case per frame)")
        ->check(kPath);
    g->add_option("--html", reports->html,
                  "Write a static HTML report into this folder (index.html; the worst frames' "
                  "pictures, difference, slider and blink views, and a plot of SSIM and PSNR)")
        ->check(kPath);
}

Command AddCompareCommand(CLI::App* app) {
    auto options = std::make_shared<CompareCommandOptions>();
    CLI::App* cmd = app->add_subcommand(
        "compare",
        "Compare two images, image sequences or videos frame by frame (idiff-style thresholds, "
        "FFmpeg's SSIM and PSNR); exit 0 same, 1 differ, 6 different size, 8 warn");
    cmd->add_option("a", options->a_path,
                    "Expected: an image, a sequence (frame pattern or folder), or a video")
        ->required();
    cmd->add_option("b", options->b_path, "Actual: the same kinds")->required();
    AddThresholdOptions(cmd, &options->thresholds);
    cmd->add_option("--diff", options->diff_path, "Two images: write |a - b| x 4 to this image")
        ->check(kPath);
    AddReportOptions(cmd, &options->reports);
    return {cmd, [options] { return RunCompare(*options, stdout); }};
}

}  // namespace mocap::app
