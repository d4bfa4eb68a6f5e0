// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The subcommands, each a function from its parsed options to success or an Error, and each
// registered on the command line by its own Add*Command (its arguments in option groups; the
// render settings' flags come from the option table, spec/flag_reader.h). main.cpp only parses
// and maps an Error to one printed line and an exit code.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "app/actor_loader.h"
#include "app/stage_loader.h"
#include "compare/comparison.h"
#include "compare/golden_store.h"
#include "compare/report_files.h"
#include "spec/frame_range.h"
#include "spec/render_spec.h"
#include "spec/settings_table.h"

namespace CLI {
class App;
}

namespace mocap::app {

struct InfoOptions {
    std::string asf_path;
    std::string amc_path;  // optional
    spec::LoadSpec load;
};

// Prints the skeleton (bones, dofs, units, scale, standing height) and, with a motion, its frame
// count and duration to `out`.
core::Expected<void> RunInfo(const InfoOptions& options, std::FILE* out);

struct JointsOptions {
    enum class Format { kCsv, kJson };
    std::string asf_path;
    std::string amc_path;
    spec::LoadSpec load;
    spec::WarpSpec warp;      // without --fps the output rate is the source rate
    spec::FrameRange frames;  // output frames, half-open
    Format format = Format::kCsv;
    int precision = 6;              // digits after the decimal point (metres: 6 = micrometres)
    spec::BallSpec ball;            // enabled (--ball): add the ball's centre as bone "ball"
    std::string output_path = "-";  // "-" = standard output
};

// Writes world joint positions per output frame: CSV `frame,bone,x,y,z` (one row per bone, bones
// in file order with root first, each bone's end point; the root's position) or JSON.
core::Expected<void> RunJoints(const JointsOptions& options);

struct WarpCommandOptions {
    std::string asf_path;
    std::string amc_path;
    spec::LoadSpec load;
    spec::WarpSpec warp;  // without --fps the output rate is the source rate, so the AMC stays
                          // at the rate its readers assume
    std::string output_path;
    bool bvh_output = false;  // write BVH (convert: unless -o ends in .amc; warp: if in .bvh)
};

// Renders the spec's output frames to a video file (libavcodec) or image files (OpenImageIO),
// rendering and encoding on two threads. Image file frame numbers are absolute output frame
// numbers, so ranges rendered apart form one sequence; video parts rendered apart join with
// RunConcat. Prints a progress line on `log` when it is a terminal (unless quiet), a summary
// line on `log` unless quiet, and with output.json a JSON summary on `out`. SIGINT/SIGTERM stop
// it (kInterrupted) with no output left under the requested name.
// `given` says where the spec's values came from, so that a value found wrong only once the
// clips are loaded (a frame past the end, a loop past the clip) is located like any other.
core::Expected<void> RunRender(const spec::RenderSpec& spec, std::span<const spec::Origin> given,
                               std::FILE* log, std::FILE* out);

// What a render keeps from one spec to the next in one process (batch): the GL context, made
// by the first render that needs one (and again when a render asks for another backend), and
// the second render thread's context on the companion backend (gl::CompanionBackend), made by
// the first render that shares its frames between two threads.
struct RenderResources {
    std::unique_ptr<gl::Context> context;
    gl::Backend asked_backend = gl::Backend::kOsMesa;
    // Not current on any thread between renders; declared after `context`, so destroyed first.
    std::unique_ptr<gl::Context> companion;
    // `context` for `backend`, current on the calling thread.
    core::Expected<gl::Context*> ContextFor(gl::Backend backend);
    // `companion` for `context` (which must exist), current on the calling thread: the caller
    // releases it and makes `context` current again.
    core::Expected<gl::Context*> CompanionContext();
};

// What a render did.
struct RenderOutcome {
    int frames = 0;             // frames written (0: an empty part, see empty_chunk_ok)
    int first_frame = 0;        // the first of them, an output frame number
    int output_frames = 0;      // frames in the whole output (the stage's), before --frames
    double fps = 0;             // output rate
    double seconds = 0;         // wall time of the frames
    std::uint64_t bytes = 0;    // bytes written
    double source_seconds = 0;  // the first actor's clip
    std::string warp;           // the first actor's warp ("speed 0.5", "none")
};

// RunRender on `resources`' context.
core::Expected<RenderOutcome> RenderWith(RenderResources* resources, const spec::RenderSpec& spec,
                                         std::span<const spec::Origin> given, std::FILE* log,
                                         std::FILE* out);

struct ConcatCommandOptions {
    std::vector<std::string> parts;
    std::string output_path;
    bool quiet = false;
};

// Joins video parts without re-encoding (see video/concat.h).
core::Expected<void> RunConcat(const ConcatCommandOptions& options, std::FILE* log);

struct CompareCommandOptions {
    std::string a_path;
    std::string b_path;
    compare::ThresholdSettings
        thresholds;         // unset: compare's defaults (ThresholdSettings::Resolve)
    std::string diff_path;  // two images: write |a - b| x 4 here when set
    compare::ReportPaths reports;
};

// Compares (compare/comparison.h), prints idiff-style statistics to `out` and writes the
// reports. Returns the exit code (0 pass, 1 differ, 6 size, 8 warn) or an Error for unreadable
// inputs and unwritable outputs.
core::Expected<int> RunCompare(const CompareCommandOptions& options, std::FILE* out);

// The exit code for a comparison's status.
int ExitCodeOf(compare::FrameStatus status);

// The compare options shared with `golden`: the thresholds' and the reports' flags.
void AddThresholdOptions(CLI::App* cmd, compare::ThresholdSettings* thresholds);
void AddReportOptions(CLI::App* cmd, compare::ReportPaths* reports);

// Writes the warped motion as AMC (see acclaim/amc_writer.h); prints a one-line summary to
// `log` unless quiet.
core::Expected<void> RunWarp(const WarpCommandOptions& options, std::FILE* log);

}  // namespace mocap::app

namespace mocap::app {

// A subcommand on the command line: `cli` is owned by the parent CLI::App; `run` does the work
// once parsing succeeded and returns the exit code (0 but for compare's 1 and 6).
struct Command {
    CLI::App* cli = nullptr;
    std::function<core::Expected<int>()> run;
};

Command AddInfoCommand(CLI::App* app);
Command AddJointsCommand(CLI::App* app);
Command AddWarpCommand(CLI::App* app);
Command AddConvertCommand(CLI::App* app);
Command AddRenderCommand(CLI::App* app);
Command AddConcatCommand(CLI::App* app);
Command AddCompareCommand(CLI::App* app);
Command AddSettingsCommand(CLI::App* app);
Command AddBatchCommand(CLI::App* app);
Command AddGoldenCommand(CLI::App* app);

}  // namespace mocap::app
