// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <cmath>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "app/commands.h"
#include "core/file_io.h"

namespace mocap::app {
namespace {

// Flushes the text buffer to the output every this many bytes, so memory stays flat.
constexpr std::size_t kFlushBytes = std::size_t{1} << 20;

// A JSON string literal for `text` (quotes, backslashes and control bytes escaped).
std::string JsonString(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// Rounds values that print as zero to +0, so output never shows "-0.000000".
double ZeroIfTiny(double v, double half_ulp_of_print) {
    return std::abs(v) < half_ulp_of_print ? 0.0 : v;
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
    auto loaded = LoadActor(options.asf_path, options.amc_path, options.load);
    if (!loaded) return loaded.error();
    const anim::Skeleton& skeleton = loaded->skeleton;
    const anim::Clip& clip = *loaded->clip;

    auto warp = ResolveWarp(options.warp, clip, clip.fps());
    if (!warp) return warp.error();
    auto range = options.frames.Resolve(warp->frames);
    if (!range) return range.error();

    auto ball = MakeBallFlight(options.ball, skeleton, clip);
    if (!ball) return ball.error();
    const std::string inputs[] = {options.asf_path, options.amc_path};
    auto out = core::OutputFile::Create(options.output_path, inputs);
    if (!out) return out.error();

    if (*ball && !options.load.quiet) PrintBallRelease(**ball, clip, stderr);
    anim::LocalPose local(skeleton);
    anim::WorldPose world(skeleton);
    const int n = skeleton.num_bones();
    const int precision = options.precision;
    const double output_fps = warp->fps;
    const bool json = options.format == JointsOptions::Format::kJson;
    const double half_ulp = 0.5 * std::pow(10.0, -precision);

    fmt::memory_buffer buf;
    if (json) {
        fmt::format_to(std::back_inserter(buf),
                       "{{\n  \"skeleton\": {},\n  \"motion\": {},\n  \"units\": \"m\",\n"
                       "  \"scale\": {},\n  \"source_fps\": {},\n  \"fps\": {},\n"
                       "  \"warp\": {},\n  \"bones\": [",
                       JsonString(options.asf_path), JsonString(options.amc_path), skeleton.scale(),
                       clip.fps(), output_fps, JsonString(warp->description));
        for (int i = 0; i < n; ++i) {
            fmt::format_to(std::back_inserter(buf), "{}{}", i ? ", " : "",
                           JsonString(skeleton.bone(skeleton.FromFileIndex(i)).name));
        }
        if (*ball) fmt::format_to(std::back_inserter(buf), ", \"ball\"");
        fmt::format_to(std::back_inserter(buf), "],\n  \"frames\": [");
    } else {
        fmt::format_to(std::back_inserter(buf), "frame,bone,x,y,z\n");
    }

    for (int k = range->begin; k < range->end; ++k) {
        // Without warp flags, output frame k is source frame k exactly (sampling at a frame
        // time returns the frame).
        const double s = warp->map.Map(k / output_fps);
        anim::SampleClip(skeleton, clip, s, &local);
        anim::ForwardKinematics(skeleton, local, &world);
        if (json) {
            fmt::format_to(std::back_inserter(buf),
                           "{}\n    {{\"frame\": {}, \"time\": {}, \"source_time\": {}, "
                           "\"positions\": [",
                           k == range->begin ? "" : ",", k, k / output_fps,
                           warp->map.Map(k / output_fps));
        }
        for (int i = 0; i < n + (*ball ? 1 : 0); ++i) {
            const bool is_ball = i == n;
            const int b = is_ball ? -1 : skeleton.FromFileIndex(i);
            const math::Vec3 w = is_ball ? (*ball)->Position(s, world) : world.positions[b];
            const math::Vec3 p(ZeroIfTiny(w.x(), half_ulp), ZeroIfTiny(w.y(), half_ulp),
                               ZeroIfTiny(w.z(), half_ulp));
            if (json) {
                fmt::format_to(std::back_inserter(buf), "{}[{:.{}f}, {:.{}f}, {:.{}f}]",
                               i ? ", " : "", p.x(), precision, p.y(), precision, p.z(), precision);
            } else {
                fmt::format_to(std::back_inserter(buf), "{},{},{:.{}f},{:.{}f},{:.{}f}\n", k,
                               is_ball ? std::string("ball") : skeleton.bone(b).name, p.x(),
                               precision, p.y(), precision, p.z(), precision);
            }
        }
        if (json) fmt::format_to(std::back_inserter(buf), "]}}");
        if (buf.size() >= kFlushBytes) {
            out->Write({buf.data(), buf.size()});
            buf.clear();
        }
    }
    if (json) fmt::format_to(std::back_inserter(buf), "\n  ]\n}}\n");
    out->Write({buf.data(), buf.size()});
    return out->Commit();
}

}  // namespace mocap::app
