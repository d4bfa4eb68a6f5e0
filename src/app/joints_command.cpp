// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "app/commands.h"
#include "core/file_io.h"
#include "pipeline/interrupt.h"
#include "spec/flag_reader.h"

namespace mocap::app {
namespace {

// Keys keep the order they are added in, so the output reads in the documented order.
using Json = nlohmann::ordered_json;

// Flushes the text buffer to the output every this many bytes, so memory stays flat.
constexpr std::size_t kFlushBytes = std::size_t{1} << 20;

// `value` as compact JSON text. nlohmann::json escapes quotes, backslashes and control bytes in
// strings; bone names and paths are bytes, not necessarily UTF-8, so a byte that is not valid
// UTF-8 becomes U+FFFD instead of throwing.
std::string Dump(const Json& value) {
    return value.dump(-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

// CSV: rounds values that print as zero to +0, so output never shows "-0.000000".
double ZeroIfTiny(double v, double half_ulp_of_print) {
    return std::abs(v) < half_ulp_of_print ? 0.0 : v;
}

// JSON: `v` rounded to P digits after the decimal point, `scale` being 10^P. nlohmann::json prints
// the shortest text that reads back as the double, so a rounded value prints with at most P
// digits after the point (trailing zeros dropped), never as -0. Where the scaled value is past a
// double's exact integers (P near 17), `v` is already as precise as it can print and is kept.
double RoundForJson(double v, double scale) {
    const double scaled = v * scale;
    if (!(std::abs(scaled) < 0x1p53)) return v;
    const double rounded = std::round(scaled) / scale;
    return rounded == 0.0 ? 0.0 : rounded;  // -0 == 0: both become +0
}

void Append(fmt::memory_buffer& buf, std::string_view text) {
    buf.append(text.data(), text.data() + text.size());
}

}  // namespace

core::Expected<void> RunJoints(const JointsOptions& options) {
    if (options.precision < 0 || options.precision > 17) {
        return core::Error(core::ErrorKind::kUsage, "--precision must be between 0 and 17");
    }
    if (options.output_path.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "-o is empty (expected a file path, or '-' for standard output)");
    }
    MOCAP_ASSIGN_OR_RETURN(const LoadedActor& loaded,
                           LoadActor(options.asf_path, options.amc_path, options.load));
    if (!loaded.clip) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("joints needs a motion: SKELETON.asf MOTION.amc, or a BVH "
                                       "(found {} alone)",
                                       options.asf_path));
    }
    const anim::Skeleton& skeleton = loaded.skeleton;
    const anim::Clip& clip = *loaded.clip;

    MOCAP_ASSIGN_OR_RETURN(const ResolvedWarp warp, ResolveWarp(options.warp, clip, clip.fps()));
    MOCAP_ASSIGN_OR_RETURN(const spec::FrameRange range, options.frames.Resolve(warp.frames));

    MOCAP_ASSIGN_OR_RETURN(const std::optional<sim::BallFlight> ball,
                           MakeBallFlight(options.ball, skeleton, clip));
    // SIGINT/SIGTERM stop between frames: the temporary file is removed, exit 130.
    const pipeline::InterruptGuard interrupt_guard;
    const std::string inputs[] = {options.asf_path, options.amc_path};
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile out,
                           core::OutputFile::Create(options.output_path, inputs));

    if (ball && !options.load.quiet) PrintBallRelease(*ball, clip, stderr);
    anim::LocalPose local(skeleton);
    anim::WorldPose world(skeleton);
    const int n = skeleton.num_bones();
    const int precision = options.precision;
    const double output_fps = warp.fps;
    const bool json = options.format == JointsOptions::Format::kJson;
    const double half_ulp = 0.5 * std::pow(10.0, -precision);

    // JSON is streamed: the header object's members first, then one frame object at a time, each
    // serialised by nlohmann::json, so memory does not grow with the clip.
    fmt::memory_buffer buf;
    if (json) {
        Json header;
        header["skeleton"] = options.asf_path;
        header["motion"] = loaded.amc_path;
        header["units"] = "m";
        header["scale"] = skeleton.scale();
        header["source_fps"] = clip.fps();
        header["fps"] = output_fps;
        header["warp"] = warp.description;
        Json bones = Json::array();
        for (int i = 0; i < n; ++i) bones.push_back(skeleton.bone(skeleton.FromFileIndex(i)).name);
        if (ball) bones.push_back("ball");
        header["bones"] = std::move(bones);
        Append(buf, "{\n");
        for (const auto& [key, value] : header.items()) {
            Append(buf, "  " + Dump(key) + ": " + Dump(value) + ",\n");
        }
        Append(buf, "  \"frames\": [");
    } else {
        fmt::format_to(std::back_inserter(buf), "frame,bone,x,y,z\n");
    }

    const double json_scale = std::pow(10.0, precision);
    for (int k = range.begin; k < range.end; ++k) {
        MOCAP_TRY(pipeline::CheckInterrupted(k));
        // Without warp flags, output frame k is source frame k exactly (sampling at a frame
        // time returns the frame).
        const double t = k / output_fps;
        const double s = warp.map.Map(t);
        anim::SampleClip(skeleton, clip, s, &local);
        anim::ForwardKinematics(skeleton, local, &world);
        Json positions = Json::array();
        for (int i = 0; i < n + (ball ? 1 : 0); ++i) {
            const bool is_ball = i == n;
            const int b = is_ball ? -1 : skeleton.FromFileIndex(i);
            const math::Vec3 w = is_ball ? ball->Position(s, world) : world.positions[b];
            if (json) {
                positions.push_back({RoundForJson(w.x(), json_scale),
                                     RoundForJson(w.y(), json_scale),
                                     RoundForJson(w.z(), json_scale)});
            } else {
                const math::Vec3 p(ZeroIfTiny(w.x(), half_ulp), ZeroIfTiny(w.y(), half_ulp),
                                   ZeroIfTiny(w.z(), half_ulp));
                fmt::format_to(std::back_inserter(buf), "{},{},{:.{}f},{:.{}f},{:.{}f}\n", k,
                               is_ball ? std::string("ball") : skeleton.bone(b).name, p.x(),
                               precision, p.y(), precision, p.z(), precision);
            }
        }
        if (json) {
            Json frame;
            frame["frame"] = k;
            frame["time"] = t;
            frame["source_time"] = s;
            frame["positions"] = std::move(positions);
            Append(buf, k == range.begin ? "\n    " : ",\n    ");
            Append(buf, Dump(frame));
        }
        if (buf.size() >= kFlushBytes) {
            out.Write({buf.data(), buf.size()});
            buf.clear();
        }
    }
    if (json) Append(buf, "\n  ]\n}\n");
    out.Write({buf.data(), buf.size()});
    return out.Commit();
}

Command AddJointsCommand(CLI::App* app) {
    struct Args {
        JointsOptions options;
        std::string format = "csv";
        std::optional<spec::FlagReader> flags;
    };
    auto args = std::make_shared<Args>();
    JointsOptions& o = args->options;
    CLI::App* cmd = app->add_subcommand(
        "joints", "Write world joint positions (metres) per output frame as CSV or JSON");
    cmd->add_option("skeleton", o.asf_path, "ASF skeleton file, or a BVH clip")->required();
    cmd->add_option("motion", o.amc_path, "AMC motion file (not with a BVH)");
    cmd->add_option("--format", args->format, "Output format: csv or json (default csv)")
        ->type_name("csv|json");
    cmd->add_option("--precision", o.precision, "Digits after the decimal point")
        ->capture_default_str();
    cmd->add_option("-o,--output", o.output_path,
                    "Output file ('-' = standard output); written to a temporary name and "
                    "renamed when complete")
        ->capture_default_str();
    args->flags.emplace(cmd, spec::kJointsCommand);
    return {cmd, [args]() -> core::Expected<int> {
                static const std::map<std::string, JointsOptions::Format> kFormats = {
                    {"csv", JointsOptions::Format::kCsv}, {"json", JointsOptions::Format::kJson}};
                const auto format = kFormats.find(args->format);
                if (format == kFormats.end()) {
                    return core::Error(
                        core::ErrorKind::kUsage,
                        fmt::format("--format is '{}' (expected csv or json)", args->format));
                }
                args->options.format = format->second;
                spec::RenderSpec spec;
                std::vector<spec::Origin> given;
                MOCAP_TRY(args->flags->Apply({&spec, &spec.actors.front()}, &given));
                args->options.load = spec.actors.front().load;
                args->options.warp = spec.actors.front().warp;
                args->options.ball = spec.actors.front().ball;
                args->options.frames = spec.output.frames;
                MOCAP_TRY(RunJoints(args->options));
                return 0;
            }};
}

}  // namespace mocap::app
