// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The subcommands, each a function from its parsed options to success or an Error. main.cpp only
// parses the command line and maps an Error to one printed line and an exit code.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "app/actor_loader.h"
#include "app/ball_options.h"
#include "app/frame_range.h"
#include "app/stage.h"
#include "app/warp_options.h"
#include "scene/camera.h"
#include "video/video_sink.h"

namespace mocap::app {

struct InfoOptions {
    std::string asf_path;
    std::string amc_path;  // optional
    LoadOptions load;
};

// Prints the skeleton (bones, dofs, units, scale, standing height) and, with a motion, its frame
// count and duration to `out`.
core::Expected<void> RunInfo(const InfoOptions& options, std::FILE* out);

struct JointsOptions {
    enum class Format { kCsv, kJson };
    std::string asf_path;
    std::string amc_path;
    LoadOptions load;
    WarpOptions warp;   // without --fps the output rate is the source rate
    FrameRange frames;  // output frames, half-open
    Format format = Format::kCsv;
    int precision = 6;  // digits after the decimal point (metres: 6 = micrometres)
    BallOptions ball = BallOptions::Off();  // --ball: add the ball's centre as bone "ball"
    std::string output_path = "-";          // "-" = standard output
};

// Writes world joint positions per output frame: CSV `frame,bone,x,y,z` (one row per bone, bones
// in file order with root first, each bone's end point; the root's position) or JSON.
core::Expected<void> RunJoints(const JointsOptions& options);

struct WarpCommandOptions {
    std::string asf_path;
    std::string amc_path;
    LoadOptions load;
    WarpOptions warp;  // without --fps the output rate is the source rate, so the AMC stays
                       // at the rate its readers assume
    std::string output_path;
};

struct RenderCommandOptions {
    std::string asf_path;
    std::string amc_path;
    LoadOptions load;
    WarpOptions warp;          // default output rate 30 fps
    FrameRange frames;         // output frames, half-open
    std::optional<int> still;  // --frame K: one frame
    std::string output_path;   // a frame pattern (frames/%04d.png) or, for one frame, a file
    int width = 1280;
    int height = 720;
    std::string antialiasing = "analytic";  // see render::ParseAntialiasing
    int shadow_map_size = 512;
    std::string gl_backend = "osmesa";
    std::string sky = "day";           // a preset, an image (equirectangular), or a folder of faces
    std::string sky_lighting = "day";  // the preset that lights an image sky
    std::string floor_image;           // empty: the procedural checker
    double floor_tile_m = 2.0;
    scene::CameraRig camera;
    BallOptions ball;  // enabled by default
    // More actors (from a scene file's further [[actor]] tables); the flags above describe the
    // first. See app/stage.h.
    ActorLook look;  // the first actor's
    std::vector<ActorOptions> extra_actors;
    // --ghost: the first actor's unwarped motion (source time = output time) drawn translucent
    // over it, or beside it with ghost_offset.
    bool ghost = false;
    math::Vec3 ghost_offset = math::Vec3::Zero();
    float ghost_opacity = 0.35f;
    std::string shader_dir;
    bool verbose = false;
    // Video output (.mp4 .mkv .mov .webm); width, height and fps come from the fields above.
    video::VideoSettings video;
    bool json = false;  // print a machine-readable summary on standard output
    // A contact sheet (one image) of COLUMNS x ROWS evenly spaced frames, or of the frames at
    // the output times `at_s` (seconds).
    std::optional<std::pair<int, int>> contact_sheet;
    std::vector<double> at_s;
    bool side_by_side = false;  // two viewports: the first actor unwarped | the stage
    bool burn_in = false;       // caption every frame: clip, frame, times, warp
};

// Renders output frames to a video file (libavcodec) or image files (OpenImageIO), rendering and
// encoding on two threads. Image file frame numbers are absolute output frame numbers, so ranges
// rendered apart form one sequence; video parts rendered apart join with RunConcat. Prints a
// progress line on `log` when it is a terminal (unless quiet), a summary line on `log` unless
// quiet, and with `json` a JSON summary on `out`. SIGINT/SIGTERM stop it (kInterrupted) with no
// output left under the requested name.
core::Expected<void> RunRender(const RenderCommandOptions& options, std::FILE* log, std::FILE* out);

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
    double fail = 0.004;        // per-channel error above which a pixel fails (1/255 = 0.0039)
    double fail_percent = 0.0;  // allowed % of failing pixels
    double hard_fail = 1.0;     // no pixel may differ by more
    std::string diff_path;      // write |a - b| x 4 here when set
};

// Prints idiff-style statistics to `out`. Returns the exit code (0 pass, 1 differ, 6 size) or
// an Error for unreadable inputs and unwritable diffs.
core::Expected<int> RunCompare(const CompareCommandOptions& options, std::FILE* out);

// Writes the warped motion as AMC (see acclaim/amc_writer.h); prints a one-line summary to
// `log` unless quiet.
core::Expected<void> RunWarp(const WarpCommandOptions& options, std::FILE* log);

}  // namespace mocap::app
