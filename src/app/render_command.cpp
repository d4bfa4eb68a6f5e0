// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "app/commands.h"
#include "gl/context.h"
#include "io/image_file.h"
#include "render/renderer.h"
#include "scene/frame_scene.h"

namespace mocap::app {
namespace {

core::Expected<gl::Backend> ParseBackend(const std::string& name) {
    if (name == "osmesa") return gl::Backend::kOsMesa;
    if (name == "egl") return gl::Backend::kEgl;
    if (name == "auto") return gl::Backend::kAuto;
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("--gl {} (expected osmesa, egl or auto)", name));
}

core::Expected<scene::SkyPreset> ParseSky(const std::string& name) {
    if (name == "day") return scene::SkyPreset::kDay;
    if (name == "dusk") return scene::SkyPreset::kDusk;
    if (name == "studio") return scene::SkyPreset::kStudio;
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("--sky {} (expected day, dusk or studio)", name));
}

}  // namespace

core::Expected<void> RunRender(const RenderCommandOptions& options, std::FILE* log) {
    auto backend = ParseBackend(options.gl_backend);
    if (!backend) return backend.error();
    // --sky: a preset, else an image file (equirectangular panorama) or a folder of six faces.
    const bool sky_is_preset =
        options.sky == "day" || options.sky == "dusk" || options.sky == "studio";
    auto sky = ParseSky(sky_is_preset ? options.sky : options.sky_lighting);
    if (!sky) return sky.error();
    auto pattern = io::FramePattern::Parse(options.output_path);
    if (!pattern) return pattern.error();
    if (!io::CanWrite(options.output_path)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}': unknown image format (expected .png, .jpg, "
                                       ".tif or .exr)",
                                       options.output_path));
    }
    auto loaded = LoadActor(options.asf_path, options.amc_path, options.load);
    if (!loaded) return loaded.error();
    const anim::Skeleton& skeleton = loaded->skeleton;
    const anim::Clip& clip = *loaded->clip;
    auto warp = ResolveWarp(options.warp, clip, 30.0);
    if (!warp) return warp.error();
    FrameRange wanted = options.frames;
    if (options.still) wanted = FrameRange{*options.still, *options.still + 1};
    auto range = wanted.Resolve(warp->frames);
    if (!range) return range.error();
    if (!pattern->has_pattern() && range->end - range->begin != 1) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}' names one file but {} frames would be "
                                       "rendered (use a frame pattern such as frames/%04d.png, "
                                       "or --frame K)",
                                       options.output_path, range->end - range->begin));
    }
    {
        namespace fs = std::filesystem;
        const fs::path first(pattern->Path(range->begin));
        const fs::path dir = first.has_parent_path() ? first.parent_path() : fs::path(".");
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) {
            return core::Error(core::ErrorKind::kOutput, core::FileLoc{options.output_path, 0, 0},
                               fmt::format("directory '{}' does not exist", dir.string()));
        }
    }
    const int ball_bone = options.ball ? skeleton.Find(options.ball_bone) : -1;
    if (options.ball && ball_bone < 0) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("the skeleton has no bone '{}' to hold the ball (use "
                                       "--ball-bone NAME or --no-ball)",
                                       options.ball_bone));
    }

    auto context = gl::Context::Create({*backend, 4, 5});
    if (!context) return context.error();
    if (options.verbose && log) {
        fmt::print(log, "gl: {} backend, {} ({})\n", gl::ToString((*context)->backend()),
                   (*context)->renderer(), (*context)->version());
    }
    render::RenderSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.msaa_samples = options.msaa;
    settings.shadow_map_size = options.shadow_map_size;
    settings.shader_dir = options.shader_dir;
    // OpenEXR keeps linear light: render into half floats and write them as they are.
    settings.linear_float = io::IsFloatFormat(options.output_path);
    if (!sky_is_preset) {
        namespace fs = std::filesystem;
        std::error_code ec;
        if (fs::is_directory(options.sky, ec)) {
            static const char* kFaces[] = {"px", "nx", "py", "ny", "pz", "nz"};
            for (const char* face : kFaces) {
                std::string found;
                for (const char* ext : {".exr", ".hdr", ".png", ".jpg", ".tif"}) {
                    const std::string candidate =
                        (fs::path(options.sky) / (face + std::string(ext))).string();
                    if (fs::exists(candidate, ec)) {
                        found = candidate;
                        break;
                    }
                }
                if (found.empty()) {
                    return core::Error(core::ErrorKind::kInput, core::FileLoc{options.sky, 0, 0},
                                       fmt::format("cubemap folder lacks face {} (expected px, "
                                                   "nx, py, ny, pz, nz as .exr/.hdr/.png/.jpg)",
                                                   face));
                }
                auto image = io::ReadLinearImage(found);
                if (!image) return image.error();
                settings.sky_faces.push_back(std::move(*image));
            }
        } else if (fs::exists(options.sky, ec)) {
            auto image = io::ReadLinearImage(options.sky);
            if (!image) return image.error();
            settings.sky_panorama = std::move(*image);
        } else {
            return core::Error(core::ErrorKind::kUsage,
                               fmt::format("--sky {}: not a preset (day, dusk, studio), an image "
                                           "or a folder of cubemap faces",
                                           options.sky));
        }
    }
    if (!options.floor_image.empty()) {
        auto image = io::ReadImage(options.floor_image);
        if (!image) return image.error();
        settings.floor_texture = std::move(*image);
        if (!(options.floor_tile_m > 0)) {
            return core::Error(core::ErrorKind::kUsage, "--floor-tile must be > 0 metres");
        }
        settings.floor_tile_m = static_cast<float>(options.floor_tile_m);
    }
    auto renderer = render::Renderer::Create(settings);
    if (!renderer) return renderer.error();

    const scene::Bounds bounds = scene::ClipBounds(skeleton, clip);
    const double aspect = static_cast<double>(options.width) / options.height;
    anim::LocalPose local(skeleton);
    anim::WorldPose world(skeleton);
    scene::FrameScene frame;
    frame.sky = *sky;
    frame.floor_center = bounds.center();
    const scene::ActorStyle style;
    core::Image image;
    core::FloatImage linear_image;
    const auto start = std::chrono::steady_clock::now();
    for (int k = range->begin; k < range->end; ++k) {
        const double s = warp->map.Map(k / warp->fps);
        anim::SampleClip(skeleton, clip, s, &local);
        anim::ForwardKinematics(skeleton, local, &world);
        frame.capsules.clear();
        scene::BuildActorGeometry(skeleton, world, style, &frame.capsules);
        if (ball_bone >= 0) {
            // Held at the middle of the hand bone (the throw's flight belongs to the ball issue).
            const int parent = skeleton.parents()[ball_bone];
            const Eigen::Vector3f mid =
                (0.5 * (world.positions[ball_bone] + world.positions[parent])).cast<float>();
            const float r = static_cast<float>(options.ball_radius_m);
            frame.capsules.push_back({mid, mid, r, {0.80f, 0.78f, 0.10f}, 0.6f});
        }
        frame.camera = scene::EvaluateRig(options.camera, skeleton, clip, bounds, s, aspect);
        if (settings.linear_float) {
            if (auto ok = (*renderer)->RenderLinear(frame, &linear_image); !ok) return ok;
            if (auto ok = io::WriteImage(pattern->Path(k), linear_image.view()); !ok) return ok;
        } else {
            if (auto ok = (*renderer)->Render(frame, &image); !ok) return ok;
            if (auto ok = io::WriteImage(pattern->Path(k), image.view()); !ok) return ok;
        }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!options.load.quiet && log) {
        const int n = range->end - range->begin;
        fmt::print(log, "rendered {} frame{} ({}x{}) to {} in {:.2f} s ({:.1f} fps)\n", n,
                   n == 1 ? "" : "s", options.width, options.height, pattern->text(), seconds,
                   n / std::max(seconds, 1e-9));
    }
    return {};
}

}  // namespace mocap::app
