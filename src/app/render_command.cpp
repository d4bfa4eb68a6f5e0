// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <memory>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"
#include "app/commands.h"
#include "app/frame_pipeline.h"
#include "app/interrupt.h"
#include "app/progress.h"
#include "core/file_io.h"
#include "gl/context.h"
#include "io/contact_sheet_sink.h"
#include "io/image_backend.h"
#include "io/image_file.h"
#include "io/image_sequence_sink.h"
#include "render/renderer.h"
#include "scene/frame_scene.h"
#include "video/ffmpeg_log.h"
#include "video/muxer.h"

namespace mocap::app {
namespace {

core::Expected<gl::Backend> ParseBackend(const std::string& name) {
    if (name == "osmesa") return gl::Backend::kOsMesa;
    if (name == "egl") return gl::Backend::kEgl;
    if (name == "auto") return gl::Backend::kAuto;
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("--gl {} (expected osmesa, egl or auto)", name));
}

bool IsSkyPreset(const std::string& name) {
    return name == "day" || name == "dusk" || name == "studio";
}

core::Expected<scene::SkyPreset> ParseSky(const std::string& name) {
    if (name == "day") return scene::SkyPreset::kDay;
    if (name == "dusk") return scene::SkyPreset::kDusk;
    if (name == "studio") return scene::SkyPreset::kStudio;
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("--sky {} (expected day, dusk or studio)", name));
}

// Every file the render reads, which no output may overwrite.
std::vector<std::string> RenderInputs(const RenderCommandOptions& options) {
    std::vector<std::string> inputs = {options.asf_path, options.amc_path};
    for (const ActorOptions& a : options.extra_actors) {
        inputs.push_back(a.asf_path);
        inputs.push_back(a.amc_path);
    }
    if (!IsSkyPreset(options.sky)) inputs.push_back(options.sky);
    if (!options.floor_image.empty()) inputs.push_back(options.floor_image);
    return inputs;
}

// The frame sink for the output path: a video file by its extension, else an image sequence
// (a frame pattern, or one file for one frame). Checks the output's directory exists.
core::Expected<std::unique_ptr<io::FrameSink>> OpenSink(const RenderCommandOptions& options,
                                                        double fps, int frame_count) {
    const std::string& path = options.output_path;
    const std::vector<std::string> inputs = RenderInputs(options);
    if (video::IsVideoPath(path)) {
        video::VideoSettings settings = options.video;
        settings.width = options.width;
        settings.height = options.height;
        settings.fps = fps;
        auto sink = video::VideoSink::Open(path, settings, inputs);
        if (!sink) return sink.error();
        return std::unique_ptr<io::FrameSink>(std::move(*sink));
    }
    auto pattern = io::FramePattern::Parse(path);
    if (!pattern) return pattern.error();
    auto writable = io::CanWrite(path);
    if (!writable) return writable.error();
    if (!*writable) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}': unknown format (expected a video .mp4, "
                                       ".mkv, .mov, .webm or images .png, .jpg, .tif, .exr)",
                                       path));
    }
    if (!pattern->has_pattern() && frame_count != 1) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}' names one file but {} frames would be "
                                       "rendered (use a frame pattern such as frames/%04d.png, "
                                       "a video such as out.mp4, or --frame K)",
                                       path, frame_count));
    }
    namespace fs = std::filesystem;
    const fs::path first(pattern->Path(0));
    const fs::path dir = first.has_parent_path() ? first.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{path, 0, 0},
                           fmt::format("directory '{}' does not exist", dir.string()));
    }
    return std::unique_ptr<io::FrameSink>(new io::ImageSequenceSink(std::move(*pattern), inputs));
}

// A contact sheet of `options.contact_sheet` tiles evenly spaced over `range` (or the output
// times --at), each captioned with its output frame and times; fills `picks` with the frames.
core::Expected<std::unique_ptr<io::FrameSink>> OpenContactSheet(const RenderCommandOptions& options,
                                                                const Stage& stage,
                                                                const FrameRange& range,
                                                                std::vector<int>* picks) {
    int columns = 0, rows = 0;
    if (!options.at_s.empty()) {
        for (double t : options.at_s) {
            const int k = static_cast<int>(std::lround(t * stage.fps()));
            if (!(t >= 0) || k >= stage.frames()) {
                return core::Error(core::ErrorKind::kUsage,
                                   fmt::format("--at {} s is outside the output (0 to {:.3f} s)", t,
                                               (stage.frames() - 1) / stage.fps()));
            }
            picks->push_back(k);
        }
        const int n = static_cast<int>(picks->size());
        columns = options.contact_sheet ? options.contact_sheet->first : std::min(n, 4);
        rows = options.contact_sheet ? options.contact_sheet->second : (n + columns - 1) / columns;
        if (columns * rows < n) {
            return core::Error(
                core::ErrorKind::kUsage,
                fmt::format("--at names {} times but the sheet has {} tiles", n, columns * rows));
        }
    } else {
        columns = options.contact_sheet->first;
        rows = options.contact_sheet->second;
        const int n = columns * rows;
        const int span = range.end - 1 - range.begin;
        for (int i = 0; i < n; ++i) {
            picks->push_back(
                range.begin +
                (n == 1 ? 0 : static_cast<int>(std::lround(double(i) * span / (n - 1)))));
        }
    }
    if (video::IsVideoPath(options.output_path) ||
        options.output_path.find('%') != std::string::npos ||
        options.output_path.find('#') != std::string::npos) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}': a contact sheet is one image (expected a "
                                       "path such as sheet.png)",
                                       options.output_path));
    }
    std::vector<std::string> captions;
    for (int k : *picks) {
        captions.push_back(fmt::format("frame {}   {:.2f} s   source {:.3f} s", k, k / stage.fps(),
                                       stage.SourceTime(0, k)));
    }
    if (auto ok = core::CheckOutputPath(options.output_path, RenderInputs(options)); !ok) {
        return ok.error();
    }
    auto sheet = io::ContactSheetSink::Create(options.output_path, columns, rows, options.width,
                                              options.height, std::move(captions));
    if (!sheet) return sheet.error();
    return std::unique_ptr<io::FrameSink>(std::move(*sheet));
}

// The image sky, when --sky names a file (equirectangular panorama) or a folder of six faces.
core::Expected<void> LoadSkyImages(const std::string& sky, render::RenderSettings* settings) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(sky, ec)) {
        static const char* kFaces[] = {"px", "nx", "py", "ny", "pz", "nz"};
        for (const char* face : kFaces) {
            std::string found;
            for (const char* ext : {".exr", ".hdr", ".png", ".jpg", ".tif"}) {
                const std::string candidate = (fs::path(sky) / (face + std::string(ext))).string();
                if (fs::exists(candidate, ec)) {
                    found = candidate;
                    break;
                }
            }
            if (found.empty()) {
                return core::Error(core::ErrorKind::kInput, core::FileLoc{sky, 0, 0},
                                   fmt::format("cubemap folder lacks face {} (expected px, nx, "
                                               "py, ny, pz, nz as .exr/.hdr/.png/.jpg)",
                                               face));
            }
            auto image = io::ReadLinearImage(found);
            if (!image) return image.error();
            const int side =
                settings->sky_faces.empty() ? image->width() : settings->sky_faces[0].width();
            if (image->width() != image->height() || image->width() != side) {
                return core::Error(core::ErrorKind::kInput, core::FileLoc{found, 0, 0},
                                   fmt::format("cubemap face is {}x{} (expected square, {}x{} "
                                               "like the first face)",
                                               image->width(), image->height(), side, side));
            }
            settings->sky_faces.push_back(std::move(*image));
        }
        return {};
    }
    if (fs::exists(sky, ec)) {
        auto image = io::ReadLinearImage(sky);
        if (!image) return image.error();
        settings->sky_panorama = std::move(*image);
        return {};
    }
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("--sky {}: not a preset (day, dusk, studio), an image or a "
                                   "folder of cubemap faces",
                                   sky));
}

// One viewport: a stage, its renderer and its camera's box.
struct View {
    Stage* stage = nullptr;
    const RenderCommandOptions* options = nullptr;
    std::unique_ptr<render::Renderer> renderer;
    scene::Bounds bounds;
    scene::FrameScene frame;
    double aspect = 1;
    core::Image image;  // this view's pixels, when it is one of several

    core::Expected<void> Render(int k, core::Image* rgba, core::FloatImage* linear) {
        stage->Build(k, &frame);
        frame.camera = scene::EvaluateRig(options->camera, stage->skeleton(0), stage->clip(0),
                                          bounds, stage->SourceTime(0, k), aspect);
        return linear ? renderer->RenderLinear(frame, linear) : renderer->Render(frame, rgba);
    }
};

core::Expected<View> MakeView(const RenderCommandOptions& options,
                              const render::RenderSettings& settings, Stage& stage,
                              scene::SkyPreset sky) {
    View view;
    view.stage = &stage;
    view.options = &options;
    auto renderer = render::Renderer::Create(settings);
    if (!renderer) return renderer.error();
    view.renderer = std::move(*renderer);
    // The fit camera frames every actor and every ball's whole flight; the other rigs centre on
    // the first actor.
    const bool fit = options.camera.kind == scene::CameraRig::Kind::kFit;
    view.bounds = fit ? stage.Bounds(true) : scene::ClipBounds(stage.skeleton(0), stage.clip(0));
    view.aspect = static_cast<double>(settings.width) / settings.height;
    view.frame.sky = sky;
    view.frame.floor_center = view.bounds.center();
    return view;
}

// `left` and `right` (equal heights) side by side in `out`.
void JoinSideBySide(const core::Image& left, const core::Image& right, core::Image* out) {
    const int w = left.width() + right.width(), h = left.height();
    if (out->width() != w || out->height() != h) *out = core::Image(w, h);
    for (int y = 0; y < h; ++y) {
        std::uint8_t* row = out->data() + static_cast<std::size_t>(y) * w * 4;
        std::memcpy(row, left.data() + static_cast<std::size_t>(y) * left.width() * 4,
                    static_cast<std::size_t>(left.width()) * 4);
        std::memcpy(row + static_cast<std::size_t>(left.width()) * 4,
                    right.data() + static_cast<std::size_t>(y) * right.width() * 4,
                    static_cast<std::size_t>(right.width()) * 4);
    }
}

// --burn-in: a caption at the bottom left (clip, output frame and time, source time, warp);
// with --side-by-side each half says which it is.
core::Expected<void> BurnIn(const RenderCommandOptions& options, const Stage& stage,
                            const Stage* original, int k, const io::ImageBackend& labels,
                            core::Image* image) {
    const int size = std::clamp(image->height() / 30, 10, 40);
    const int margin = size / 2;
    const int half = original ? image->width() / 2 : 0;
    if (original) {
        if (auto ok = labels.draw_label(image, margin, margin + size, "original", size); !ok) {
            return ok;
        }
        if (auto ok = labels.draw_label(image, half + margin, margin + size,
                                        "warped: " + stage.warp_description(0), size);
            !ok) {
            return ok;
        }
    }
    if (!options.burn_in) return {};
    const std::string clip = std::filesystem::path(options.amc_path).filename().string();
    const std::string text =
        fmt::format("{}   frame {}   {:.3f} s   source {:.3f} s   {}", clip, k, k / stage.fps(),
                    stage.SourceTime(0, k), stage.warp_description(0));
    return labels.draw_label(image, half + margin, image->height() - margin, text, size);
}

// The stage's actors: the first from the command line (or the scene file's first actor), the
// scene file's others, and the ghost.
std::vector<ActorOptions> StageActors(const RenderCommandOptions& options) {
    std::vector<ActorOptions> actors;
    ActorOptions first;
    first.look = options.look;
    if (first.look.name.empty()) first.look.name = options.amc_path;
    first.asf_path = options.asf_path;
    first.amc_path = options.amc_path;
    first.load = options.load;
    first.warp = options.warp;
    first.ball = options.ball;
    actors.push_back(first);
    for (ActorOptions extra : options.extra_actors) {
        extra.load.quiet = extra.load.quiet || options.load.quiet;  // -q silences every actor
        actors.push_back(std::move(extra));
    }
    if (options.ghost) {
        ActorOptions ghost = first;
        ghost.look.name = "ghost";
        ghost.look.color.reset();
        ghost.unwarped = true;
        ghost.look.opacity = options.ghost_opacity;
        ghost.look.placement.offset_m += options.ghost_offset;
        actors.push_back(ghost);
    }
    return actors;
}

core::Expected<render::RenderSettings> MakeRenderSettings(const RenderCommandOptions& options,
                                                          bool linear_float) {
    render::RenderSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.antialiasing = *render::ParseAntialiasing(options.antialiasing);
    settings.shadow_map_size = options.shadow_map_size;
    settings.shader_dir = options.shader_dir;
    // OpenEXR keeps linear light: render into half floats and write them as they are.
    settings.linear_float = linear_float;
    if (!IsSkyPreset(options.sky)) {
        if (auto ok = LoadSkyImages(options.sky, &settings); !ok) return ok.error();
    }
    if (!options.floor_image.empty()) {
        if (!(options.floor_tile_m > 0)) {
            return core::Error(core::ErrorKind::kUsage, "--floor-tile must be > 0 metres");
        }
        auto image = io::ReadImage(options.floor_image);
        if (!image) return image.error();
        settings.floor_texture = std::move(*image);
        settings.floor_tile_m = static_cast<float>(options.floor_tile_m);
    }
    return settings;
}

// The process's peak resident memory so far, in MiB.
double PeakRssMb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

void PrintJsonSummary(std::FILE* out, const RenderCommandOptions& options, double fps,
                      const PipelineStats& stats, std::uint64_t bytes) {
    auto rate = [](int frames, double seconds) { return seconds > 0 ? frames / seconds : 0.0; };
    std::string escaped;
    for (char c : options.output_path) {
        if (c == '"' || c == '\\') escaped += '\\';
        escaped += c;
    }
    fmt::print(out,
               "{{\"output\": \"{}\", \"frames\": {}, \"width\": {}, \"height\": {}, "
               "\"fps\": {}, \"seconds\": {:.4f}, \"frames_per_second\": {:.3f}, "
               "\"render_seconds\": {:.4f}, \"render_fps\": {:.3f}, \"encode_seconds\": {:.4f}, "
               "\"encode_fps\": {:.3f}, \"bytes\": {}, \"peak_rss_mb\": {:.1f}}}\n",
               escaped, stats.frames, options.width, options.height, fps, stats.seconds,
               rate(stats.frames, stats.seconds), stats.render_s,
               rate(stats.frames, stats.render_s), stats.sink_s, rate(stats.frames, stats.sink_s),
               bytes, PeakRssMb());
}

}  // namespace

core::Expected<void> RunRender(const RenderCommandOptions& options, std::FILE* log,
                               std::FILE* out) {
    auto backend = ParseBackend(options.gl_backend);
    if (!backend) return backend.error();
    // --sky: a preset, else an image file (equirectangular panorama) or a folder of six faces,
    // lit by the --sky-lighting preset.
    auto sky = ParseSky(IsSkyPreset(options.sky) ? options.sky : options.sky_lighting);
    if (!sky) return sky.error();
    std::vector<ActorOptions> actors = StageActors(options);
    ActorOptions first = actors.front();
    auto stage = Stage::Load(std::move(actors), 30.0);
    if (!stage) return stage.error();
    // --side-by-side: the first actor unwarped on the left, the stage on the right.
    std::optional<Stage> original;
    if (options.side_by_side) {
        if (options.width % 2 != 0) {
            return core::Error(
                core::ErrorKind::kUsage,
                fmt::format("--side-by-side needs an even --width (got {})", options.width));
        }
        first.unwarped = true;
        auto loaded = Stage::Load({std::move(first)}, stage->fps());
        if (!loaded) return loaded.error();
        original = std::move(*loaded);
    }
    const double fps = stage->fps();
    const int total_frames = std::max(stage->frames(), original ? original->frames() : 0);
    FrameRange wanted = options.frames;
    if (options.still) wanted = FrameRange{*options.still, *options.still + 1};
    auto range = wanted.Resolve(total_frames);
    if (!range) return range.error();
    // The frames to render: the range, or a contact sheet's picks.
    std::vector<int> picks;
    core::Expected<std::unique_ptr<io::FrameSink>> sink =
        core::Error(core::ErrorKind::kInternal, "");
    if (options.contact_sheet || !options.at_s.empty()) {
        auto sheet = OpenContactSheet(options, *stage, *range, &picks);
        if (!sheet) return sheet.error();
        sink = std::move(*sheet);
    } else {
        video::ConfigureFfmpegLog(options.verbose);
        sink = OpenSink(options, fps, range->end - range->begin);
    }
    if (!sink) return sink.error();
    const int count = picks.empty() ? range->end - range->begin : static_cast<int>(picks.size());
    auto frame_at = [&](int i) { return picks.empty() ? range->begin + i : picks[i]; };
    const bool linear = (*sink)->wants_linear();
    if (linear && (options.side_by_side || options.burn_in)) {
        return core::Error(core::ErrorKind::kUsage,
                           "--side-by-side and --burn-in need an 8-bit output (not .exr)");
    }
    auto settings = MakeRenderSettings(options, linear);
    if (!settings) return settings.error();
    if (original) settings->width /= 2;

    auto context = gl::Context::Create({*backend, 4, 5});
    if (!context) return context.error();
    if (options.verbose && log) {
        fmt::print(log, "gl: {} backend, {} ({})\n", gl::ToString((*context)->backend()),
                   (*context)->renderer(), (*context)->version());
        fmt::print(log, "{}\n", (*sink)->Describe());
    }
    // One view per viewport, each with its own renderer (its background cache and dirty
    // rectangles are per view) sharing the context.
    std::vector<View> views;
    for (Stage* s : {original ? &*original : nullptr, &*stage}) {
        if (!s) continue;
        auto view = MakeView(options, *settings, *s, *sky);
        if (!view) return view.error();
        views.push_back(std::move(*view));
    }
    const io::ImageBackend* labels = nullptr;
    if (options.burn_in || original) {
        auto images = io::GetImageBackend();
        if (!images) return images.error();
        labels = *images;
    }
    auto render_frame = [&](int k, FrameSlot* slot) -> core::Expected<void> {
        if (linear) return views[0].Render(k, nullptr, &slot->linear);
        if (views.size() == 1) {
            if (auto ok = views[0].Render(k, &slot->rgba, nullptr); !ok) return ok;
        } else {
            for (View& v : views) {
                if (auto ok = v.Render(k, &v.image, nullptr); !ok) return ok;
            }
            JoinSideBySide(views[0].image, views[1].image, &slot->rgba);
        }
        if (labels)
            return BurnIn(options, *stage, original ? &*original : nullptr, k, *labels,
                          &slot->rgba);
        return {};
    };

    if (log) stage->PrintBallReleases(log);
    InterruptGuard interrupt_guard;
    ProgressLine progress(log, !options.load.quiet);
    PipelineOptions pipeline;
    pipeline.progress = [&](int done, int total) { progress.Update(done, total); };
    pipeline.interrupted = [] { return InterruptGuard::received(); };
    auto stats = RunFramePipeline(count, frame_at, render_frame, sink->get(), pipeline);
    progress.Finish();
    if (!stats) return stats.error();
    const std::uint64_t bytes = (*sink)->bytes_written();
    if (!options.load.quiet && log) {
        const int n = stats->frames;
        fmt::print(log,
                   "rendered {} frame{} ({}x{}) to {} in {:.2f} s ({:.1f} fps; render {:.1f} fps, "
                   "encode {:.1f} fps)\n",
                   n, n == 1 ? "" : "s", options.width, options.height, options.output_path,
                   stats->seconds, n / std::max(stats->seconds, 1e-9),
                   n / std::max(stats->render_s, 1e-9), n / std::max(stats->sink_s, 1e-9));
    }
    if (options.json && out) PrintJsonSummary(out, options, fps, *stats, bytes);
    return {};
}

}  // namespace mocap::app
