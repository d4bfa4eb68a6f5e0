// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// mocap-render: the command line. Parses arguments (CLI11) into the options structs of
// app/commands.h and runs one subcommand. Every failure is printed as one line,
// "error: FILE:LINE:COL: what is wrong (what was expected)", with an exit code from ExitCode.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <string>

#include "app/cli_checks.h"
#include "app/commands.h"
#include "app/exit_code.h"
#include "app/scene_file.h"

namespace {

using mocap::app::ExitCode;

int Fail(ExitCode code, const std::string& message) {
    fmt::print(stderr, "error: {}\n", message);
    return static_cast<int>(code);
}

// Shared by every subcommand that loads a motion.
void AddLoadOptions(CLI::App* cmd, mocap::app::LoadOptions* load, double* scale) {
    cmd->add_option("--scale", *scale,
                    "World units (metres) per file length unit; default 0.0254/L from the ASF's "
                    "':units length L' (--scale 1 keeps raw file units)")
        ->check(mocap::app::Finite())
        ->check(CLI::PositiveNumber);
    cmd->add_option("--source-fps", load->source_fps,
                    "Frame rate of the AMC (the format stores none; CMU captures at 120)")
        ->check(mocap::app::Finite())
        ->check(CLI::Range(1e-3, 1e5))
        ->capture_default_str();
    cmd->add_flag("-q,--quiet", load->quiet, "Do not print warnings");
}

}  // namespace

namespace {
int Run(int argc, char** argv);
}  // namespace

// Anything thrown past the subcommands (out of memory, a library's exception) is still one line
// and a documented exit code, never an abort.
int main(int argc, char** argv) {
    try {
        return Run(argc, argv);
    } catch (const std::bad_alloc&) {
        return Fail(ExitCode::kInternal, "out of memory");
    } catch (const std::exception& e) {
        return Fail(ExitCode::kInternal, fmt::format("unexpected failure: {}", e.what()));
    }
}

namespace {

int Run(int argc, char** argv) {
    CLI::App app{"mocap-render: headless renderer and toolkit for Acclaim ASF/AMC motion capture",
                 "mocap-render"};
    app.set_version_flag("--version", "mocap-render 0.1.0");
    app.require_subcommand(1);
    app.get_formatter()->column_width(34);

    // info
    mocap::app::InfoOptions info;
    double info_scale = 0;
    CLI::App* info_cmd =
        app.add_subcommand("info", "Describe a skeleton (bones, dofs, units, height) and a motion");
    info_cmd->add_option("skeleton", info.asf_path, "ASF skeleton file")->required();
    info_cmd->add_option("motion", info.amc_path, "AMC motion file (optional)");
    AddLoadOptions(info_cmd, &info.load, &info_scale);

    // joints
    mocap::app::JointsOptions joints;
    mocap::app::WarpFlags joints_warp;
    double joints_scale = 0;
    std::string joints_frames;
    std::string joints_format = "csv";
    CLI::App* joints_cmd = app.add_subcommand(
        "joints", "Write world joint positions (metres) per output frame as CSV or JSON");
    joints_cmd->add_option("skeleton", joints.asf_path, "ASF skeleton file")->required();
    joints_cmd->add_option("motion", joints.amc_path, "AMC motion file")->required();
    AddLoadOptions(joints_cmd, &joints.load, &joints_scale);
    joints_warp.AddTo(joints_cmd);
    joints_cmd->add_flag("--ball", joints.ball.enabled,
                         "Add the ball's centre to every frame, as bone \"ball\"");
    std::vector<double> joints_ball_offset;
    mocap::app::AddBallFlags(joints_cmd, &joints.ball, &joints_ball_offset);
    joints_cmd->add_option("--frames", joints_frames,
                           "Output frames A:B, half-open (A <= frame < B), 0-based; A: or :B "
                           "leave an end open");
    joints_cmd->add_option("--format", joints_format, "Output format")
        ->check(CLI::IsMember({"csv", "json"}))
        ->capture_default_str();
    joints_cmd->add_option("--precision", joints.precision, "Digits after the decimal point")
        ->capture_default_str();
    joints_cmd
        ->add_option("-o,--output", joints.output_path,
                     "Output file ('-' = standard output); written to a temporary name "
                     "and renamed when complete")
        ->capture_default_str();

    // warp
    mocap::app::WarpCommandOptions warp;
    mocap::app::WarpFlags warp_flags;
    double warp_scale = 0;
    CLI::App* warp_cmd = app.add_subcommand(
        "warp", "Time-warp a motion and write it as AMC (Euler angles in each bone's order)");
    warp_cmd->add_option("skeleton", warp.asf_path, "ASF skeleton file")->required();
    warp_cmd->add_option("motion", warp.amc_path, "AMC motion file")->required();
    warp_cmd
        ->add_option("-o,--output", warp.output_path,
                     "Output AMC (never the input; written to a temporary name and renamed "
                     "when complete)")
        ->required();
    AddLoadOptions(warp_cmd, &warp.load, &warp_scale);
    warp_flags.AddTo(warp_cmd);

    // render
    mocap::app::RenderCommandOptions render;
    mocap::app::WarpFlags render_warp;
    double render_scale = 0;
    std::string render_frames;
    std::string camera_kind = "fit";
    int still = -1;
    CLI::App* render_cmd = app.add_subcommand(
        "render",
        "Render the motion offscreen (OpenGL 4.5 core on OSMesa) to a video or image files; "
        "`render SCENE.toml [flags]` reads the settings from a scene file, flags overriding it");
    render_cmd->add_option("skeleton", render.asf_path, "ASF skeleton file, or a SCENE.toml")
        ->required();
    render_cmd->add_option("motion", render.amc_path, "AMC motion file (not with a scene file)");
    render_cmd->add_option("-o,--output", render.output_path,
                           "Output: a video (.mp4 .mkv .mov .webm), a frame pattern "
                           "(frames/%04d.png, frames/####.png; png jpg tif exr) or one image "
                           "with --frame");
    AddLoadOptions(render_cmd, &render.load, &render_scale);
    render_cmd->add_option("--frame", still, "Render only output frame K (0-based)");
    render_cmd->add_option("--frames", render_frames, "Output frames A:B, half-open, 0-based");
    render_cmd->add_option("--width", render.width, "Image width in pixels")->capture_default_str();
    render_cmd->add_option("--height", render.height, "Image height in pixels")
        ->capture_default_str();
    render_cmd
        ->add_option("--aa", render.antialiasing,
                     "Antialiasing: analytic (each pixel's exact coverage of the capsules), "
                     "msaa2, msaa4, msaa8 (hardware multisampling) or none")
        ->check(CLI::IsMember({"analytic", "msaa2", "msaa4", "msaa8", "none"}))
        ->capture_default_str();
    render_cmd
        ->add_option("--shadow-map", render.shadow_map_size,
                     "Shadow map size in texels (fitted to the actors)")
        ->check(CLI::Range(64, 8192))
        ->capture_default_str();
    render_cmd
        ->add_option("--sky", render.sky,
                     "Sky: day, dusk, studio, an equirectangular image (exr hdr png jpg), or a "
                     "folder of cubemap faces px nx py ny pz nz")
        ->capture_default_str();
    render_cmd
        ->add_option("--sky-lighting", render.sky_lighting,
                     "Preset whose sun and ambient light an image sky")
        ->check(CLI::IsMember({"day", "dusk", "studio"}))
        ->capture_default_str();
    render_cmd->add_option("--floor", render.floor_image,
                           "Floor texture image (png jpg tif), tiled; default a checker");
    render_cmd->add_option("--floor-tile", render.floor_tile_m, "Floor texture repeat in metres")
        ->check(mocap::app::Finite())
        ->capture_default_str();
    render_cmd->add_option("--camera", camera_kind, "Camera rig: fit, orbit, follow or lookat")
        ->check(CLI::IsMember({"fit", "orbit", "follow", "lookat"}))
        ->capture_default_str();
    render_cmd
        ->add_option("--azimuth", render.camera.azimuth_deg,
                     "Camera azimuth in degrees from +z (where the actor faces) toward +x")
        ->check(mocap::app::Finite())
        ->capture_default_str();
    render_cmd
        ->add_option("--elevation", render.camera.elevation_deg,
                     "Camera elevation in degrees above the floor")
        ->check(mocap::app::Finite())
        ->capture_default_str();
    render_cmd->add_option("--fov", render.camera.fov_y_deg, "Vertical field of view in degrees")
        ->check(mocap::app::Finite())
        ->check(CLI::Range(5.0, 120.0))
        ->capture_default_str();
    double distance = 0;
    render_cmd->add_option("--distance", distance, "Camera distance in metres (orbit, follow)")
        ->check(mocap::app::Finite())
        ->check(CLI::PositiveNumber);
    std::vector<double> eye, target;
    render_cmd->add_option("--eye", eye, "Camera position X,Y,Z in metres (lookat)")
        ->delimiter(',')
        ->expected(3);
    render_cmd
        ->add_option("--target", target,
                     "Point looked at X,Y,Z in metres (orbit, lookat; default: the clip's "
                     "centre)")
        ->delimiter(',')
        ->expected(3);
    render_cmd->add_flag("--ball,!--no-ball", render.ball.enabled,
                         "Draw the ball (default) or not");
    std::vector<double> render_ball_offset;
    render_cmd->add_flag("--ghost", render.ghost,
                         "Also draw the unwarped motion, translucent, over the warped one");
    std::vector<double> ghost_offset;
    render_cmd
        ->add_option("--ghost-offset", ghost_offset,
                     "Move the ghost by X,Y,Z metres (e.g. 1.5,0,0: beside the warped actor)")
        ->delimiter(',')
        ->expected(3);
    mocap::app::AddBallFlags(render_cmd, &render.ball, &render_ball_offset);
    render_cmd->add_option("--gl", render.gl_backend, "OpenGL backend: osmesa, egl or auto")
        ->capture_default_str();
    render_cmd->add_option("--shader-dir", render.shader_dir,
                           "Load GLSL from this folder instead of the embedded copies");
    render_cmd->add_flag("-v,--verbose", render.verbose,
                         "Report the GL renderer and version, and the encoder settings");
    render_cmd->add_flag("--side-by-side", render.side_by_side,
                         "Two viewports in one frame: the unwarped motion | the warped one");
    render_cmd->add_flag("--burn-in", render.burn_in,
                         "Caption every frame: clip, output frame and time, source time, warp");
    std::string contact_sheet;
    render_cmd->add_option(
        "--contact-sheet", contact_sheet,
        "One image of COLSxROWS evenly spaced frames, captioned with their times");
    render_cmd
        ->add_option("--at", render.at_s,
                     "Contact sheet of the frames at these output times T1,T2,... (s)")
        ->delimiter(',');
    render_cmd->add_flag("--json", render.json,
                         "Print a JSON summary (frames, seconds, fps per stage, bytes) on stdout");
    render_cmd
        ->add_option("--crf", render.video.crf,
                     "Video quality, constant rate factor (x264 0..51, VP9 0..63; lower is "
                     "better)")
        ->capture_default_str();
    render_cmd
        ->add_option("--preset", render.video.preset,
                     "x264 speed preset (ultrafast ... veryslow; mapped to VP9's cpu-used)")
        ->capture_default_str();
    render_cmd->add_option("--gop", render.video.gop_frames,
                           "Key frame interval in frames (default: 2 seconds of video)");
    render_cmd->add_flag("--lossless", render.video.lossless,
                         "Lossless video: FFV1 planar RGB in .mkv (decodes to the rendered bytes)");
    render_cmd
        ->add_option("--encoder-threads", render.video.threads,
                     "Video encoder threads (0 = half the cores; pin it for byte-identical files "
                     "across machines)")
        ->check(CLI::Range(0, 64))
        ->capture_default_str();
    render_warp.AddTo(render_cmd);

    // concat
    mocap::app::ConcatCommandOptions concat;
    CLI::App* concat_cmd = app.add_subcommand(
        "concat",
        "Join videos rendered with the same settings (e.g. --frames parts) without re-encoding");
    concat_cmd->add_option("parts", concat.parts, "Video files, in order")->required();
    concat_cmd->add_option("-o,--output", concat.output_path, "Output video")->required();
    concat_cmd->add_flag("-q,--quiet", concat.quiet, "Do not print the summary line");

    // compare
    mocap::app::CompareCommandOptions compare;
    CLI::App* compare_cmd = app.add_subcommand(
        "compare", "Compare two images (idiff-style); exit 0 same, 1 differ, 6 different size");
    compare_cmd->add_option("a", compare.a_path, "First image")->required();
    compare_cmd->add_option("b", compare.b_path, "Second image")->required();
    compare_cmd
        ->add_option("--fail", compare.fail, "Per-channel error (0..1) above which a pixel fails")
        ->capture_default_str();
    compare_cmd
        ->add_option("--failpercent", compare.fail_percent, "Percentage of failing pixels allowed")
        ->capture_default_str();
    compare_cmd
        ->add_option("--hardfail", compare.hard_fail, "Largest per-channel error allowed anywhere")
        ->capture_default_str();
    compare_cmd->add_option("--diff", compare.diff_path, "Write |a - b| x 4 to this image");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return Fail(ExitCode::kUsage, fmt::format("{} (run 'mocap-render --help')", e.what()));
    }

    // A file-size limit (ulimit -f) must fail a write with EFBIG, reported and cleaned up, not
    // kill the process and leave its temporary file behind.
    std::signal(SIGXFSZ, SIG_IGN);
    mocap::core::Expected<void> result;
    if (info_cmd->parsed()) {
        if (info_cmd->count("--scale")) info.load.scale = info_scale;
        result = mocap::app::RunInfo(info, stdout);
    } else if (joints_cmd->parsed()) {
        if (joints_cmd->count("--scale")) joints.load.scale = joints_scale;
        mocap::app::CollectBallOffset(joints_ball_offset, &joints.ball);
        auto warp_options = joints_warp.Collect();
        if (!warp_options) return Fail(ExitCode::kUsage, warp_options.error().ToString());
        joints.warp = std::move(*warp_options);
        if (!joints_frames.empty()) {
            auto range = mocap::app::ParseFrameRange(joints_frames);
            if (!range) return Fail(ExitCode::kUsage, range.error().ToString());
            joints.frames = *range;
        }
        joints.format = joints_format == "json" ? mocap::app::JointsOptions::Format::kJson
                                                : mocap::app::JointsOptions::Format::kCsv;
        result = mocap::app::RunJoints(joints);
    } else if (compare_cmd->parsed()) {
        auto code = mocap::app::RunCompare(compare, stdout);
        if (!code) {
            return Fail(mocap::app::ExitCodeFor(code.error().kind()), code.error().ToString());
        }
        return *code;
    } else if (render_cmd->parsed()) {
        if (render_cmd->count("--scale")) render.load.scale = render_scale;
        mocap::app::CollectBallOffset(render_ball_offset, &render.ball);
        if (ghost_offset.size() == 3) {
            render.ghost = true;
            render.ghost_offset =
                mocap::math::Vec3(ghost_offset[0], ghost_offset[1], ghost_offset[2]);
        }
        if (render_cmd->count("--distance")) render.camera.distance_m = distance;
        if (!contact_sheet.empty()) {
            auto layout = mocap::app::ParseSheetLayout(contact_sheet);
            if (!layout) return Fail(ExitCode::kUsage, layout.error().ToString());
            render.contact_sheet = *layout;
        }
        if (render_cmd->count("--azimuth")) render.camera.auto_azimuth = false;
        if (eye.size() == 3) render.camera.eye = mocap::math::Vec3(eye[0], eye[1], eye[2]);
        if (target.size() == 3) {
            render.camera.target = mocap::math::Vec3(target[0], target[1], target[2]);
        }
        if (render_cmd->count("--frame")) render.still = still;
        if (!render_frames.empty()) {
            auto range = mocap::app::ParseFrameRange(render_frames);
            if (!range) return Fail(ExitCode::kUsage, range.error().ToString());
            render.frames = *range;
        }
        using Kind = mocap::scene::CameraRig::Kind;
        render.camera.kind = camera_kind == "orbit"    ? Kind::kOrbit
                             : camera_kind == "follow" ? Kind::kFollow
                             : camera_kind == "lookat" ? Kind::kLookAt
                                                       : Kind::kFit;
        auto warp_options = render_warp.Collect();
        if (!warp_options) return Fail(ExitCode::kUsage, warp_options.error().ToString());
        render.warp = std::move(*warp_options);
        const std::string& first = render.asf_path;
        const bool scene_file = first.size() > 5 && first.substr(first.size() - 5) == ".toml";
        if (scene_file) {
            if (!render.amc_path.empty()) {
                return Fail(ExitCode::kUsage,
                            "render SCENE.toml takes no motion file (the scene "
                            "names it)");
            }
            auto given = [&](const char* flag) { return render_cmd->count(flag) > 0; };
            if (auto ok = mocap::app::LoadSceneFile(first, given, &render); !ok) {
                return Fail(mocap::app::ExitCodeFor(ok.error().kind()), ok.error().ToString());
            }
        } else if (render.amc_path.empty()) {
            return Fail(ExitCode::kUsage, "render needs SKELETON.asf MOTION.amc (or SCENE.toml)");
        }
        if (render.output_path.empty()) {
            return Fail(ExitCode::kUsage, "render needs -o OUT (or [output] path in the scene)");
        }
        result = mocap::app::RunRender(render, stderr, stdout);
    } else if (concat_cmd->parsed()) {
        result = mocap::app::RunConcat(concat, stderr);
    } else if (warp_cmd->parsed()) {
        if (warp_cmd->count("--scale")) warp.load.scale = warp_scale;
        auto warp_options = warp_flags.Collect();
        if (!warp_options) return Fail(ExitCode::kUsage, warp_options.error().ToString());
        warp.warp = std::move(*warp_options);
        result = mocap::app::RunWarp(warp, stderr);
    }
    if (!result) {
        return Fail(mocap::app::ExitCodeFor(result.error().kind()), result.error().ToString());
    }
    return static_cast<int>(ExitCode::kOk);
}

}  // namespace
