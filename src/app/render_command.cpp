// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `render`: the spec from a scene file and the flags, the stage loaded from it, one view per
// viewport, and the frame pipeline from the renderer to the sink.
#include <fmt/format.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/commands.h"
#include "app/render_sinks.h"
#include "app/render_threads.h"
#include "app/render_views.h"
#include "bvh/bvh_parser.h"
#include "core/file_io.h"
#include "core/usable_cores.h"
#include "gl/context.h"
#include "io/image_backend.h"
#include "pipeline/frame_pipeline.h"
#include "pipeline/interrupt.h"
#include "pipeline/progress.h"
#include "spec/flag_reader.h"
#include "spec/look_preset.h"
#include "spec/scene_reader.h"
#include "video/ffmpeg_log.h"
#include "video/muxer.h"
#include "video/video_sink.h"

namespace mocap::app {
namespace {

// The stage's actors: the spec's, and the ghost (the first actor unwarped, translucent).
std::vector<spec::ActorSpec> StageActors(const spec::RenderSpec& spec) {
    std::vector<spec::ActorSpec> actors = spec.actors;
    if (spec.ghost.enabled) {
        spec::ActorSpec ghost = spec.actors.front();
        ghost.look.name = "ghost";
        ghost.look.color.reset();
        ghost.unwarped = true;
        ghost.look.opacity = spec.ghost.opacity;
        ghost.look.placement.offset_m += spec.ghost.offset_m;
        actors.push_back(std::move(ghost));
    }
    return actors;
}

// The process's peak resident memory so far, in MiB.
double PeakRssMb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

void PrintSummary(std::FILE* log, const spec::RenderSpec& spec,
                  const pipeline::PipelineStats& stats) {
    const int n = stats.frames;
    fmt::print(log,
               "rendered {} frame{} ({}x{}) to {} in {:.2f} s ({:.1f} fps; render {:.1f} fps, "
               "encode {:.1f} fps)\n",
               n, n == 1 ? "" : "s", spec.output.width, spec.output.height, spec.output.path,
               stats.seconds, n / std::max(stats.seconds, 1e-9), n / std::max(stats.render_s, 1e-9),
               n / std::max(stats.sink_s, 1e-9));
}

// CPU milliseconds per frame by stage: the process's CPU during the run less the sink
// thread's and the readback is "render" (FK, scene, and the GL passes, llvmpipe's threads
// included); the sink's stages as it reports them, and what else its thread did.
nlohmann::ordered_json CpuPerFrame(const pipeline::PipelineStats& stats, double readback_s,
                                   const std::vector<io::StageCpu>& sink_stages) {
    const double per_frame = 1000.0 / std::max(stats.frames, 1);
    nlohmann::ordered_json ms = {
        {"render", (stats.cpu_s - stats.sink_cpu_s - readback_s) * per_frame},
        {"readback", readback_s * per_frame}};
    double staged = 0;
    for (const io::StageCpu& stage : sink_stages) {
        ms[stage.name] = stage.seconds * per_frame;
        staged += stage.seconds;
    }
    ms[sink_stages.empty() ? "sink" : "sink_other"] = (stats.sink_cpu_s - staged) * per_frame;
    ms["total"] = stats.cpu_s * per_frame;
    return ms;
}

// One JSON object on one line. The output path is bytes, not necessarily UTF-8: an invalid
// byte becomes U+FFFD rather than an exception.
void PrintJsonSummary(std::FILE* out, const spec::RenderSpec& spec, double fps,
                      const pipeline::PipelineStats& stats, std::uint64_t bytes,
                      const nlohmann::ordered_json& cpu_ms_per_frame) {
    auto rate = [](int frames, double seconds) { return seconds > 0 ? frames / seconds : 0.0; };
    nlohmann::ordered_json summary = {
        {"output", spec.output.path},
        {"frames", stats.frames},
        {"width", spec.output.width},
        {"height", spec.output.height},
        {"fps", fps},
        {"seconds", stats.seconds},
        {"frames_per_second", rate(stats.frames, stats.seconds)},
        {"render_seconds", stats.render_s},
        {"render_fps", rate(stats.frames, stats.render_s)},
        {"encode_seconds", stats.sink_s},
        {"encode_fps", rate(stats.frames, stats.sink_s)},
        {"bytes", bytes},
        {"peak_rss_mb", PeakRssMb()},
        {"cpu_ms_per_frame", cpu_ms_per_frame},
    };
    const std::string text =
        summary.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
    fmt::print(out, "{}\n", text);
}

// A render under way: the stages, what to render and where, and the views drawing it.
struct RenderJob {
    const spec::RenderSpec* spec = nullptr;
    std::optional<scene::Stage> stage;
    std::optional<scene::Stage> original;  // --side-by-side: the first actor unwarped
    std::vector<int> picks;                // a contact sheet's frames; empty: `range`
    spec::FrameRange range;
    std::unique_ptr<io::FrameSink> sink;
    std::unique_ptr<gl::Context> context;  // declared before the views: destroyed after them
    std::vector<View> views;
    const io::ImageBackend* labels = nullptr;  // captions (burn-in, side-by-side)

    int count() const {
        return picks.empty() ? range.end - range.begin : static_cast<int>(picks.size());
    }
    int frame_at(int i) const { return picks.empty() ? range.begin + i : picks[i]; }
};

// The frames of `spec`'s chunk of `range` (see spec::ChunkFrames): whole GOPs of a video, or
// frames of an image sequence.
core::Expected<spec::FrameRange> ChunkRange(const spec::RenderSpec& spec, double fps,
                                            const spec::FrameRange& range) {
    const spec::Chunk chunk = *spec.output.chunk;
    if (spec.output.still || spec.output.contact_sheet || !spec.output.at_s.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "chunk splits a video or an image sequence (not a still or a contact "
                           "sheet)");
    }
    int gop = 1;
    if (video::IsVideoPath(spec.output.path)) {
        video::VideoSettings settings = spec.video;
        settings.fps = fps;
        gop = video::GopFrames(settings);
    }
    const spec::FrameRange part = spec::ChunkFrames(range, gop, chunk);
    if (part.begin == part.end && !spec.output.empty_chunk_ok) {
        const int groups = (range.end - range.begin + gop - 1) / gop;
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("chunk {}/{} has no frames: the {} frames make {} "
                                       "whole GOP{} of {} frames (expected N at most the GOPs)",
                                       chunk.index, chunk.count, range.end - range.begin, groups,
                                       groups == 1 ? "" : "s", gop));
    }
    return part;
}

// The stage, the side-by-side original, the frames and the sink. On a failure a setting is to
// blame for, `blame` names it.
core::Expected<void> PrepareJob(const spec::RenderSpec& spec, RenderJob* job, spec::Blame* blame) {
    job->spec = &spec;
    MOCAP_ASSIGN_OR_RETURN(job->stage, LoadStage(StageActors(spec), 30.0, blame, spec.figure));
    if (spec.output.side_by_side) {
        if (spec.output.width % 2 != 0) {
            return core::Error(
                core::ErrorKind::kUsage,
                fmt::format("side by side needs an even width (got {})", spec.output.width));
        }
        spec::ActorSpec first = spec.actors.front();
        first.unwarped = true;
        MOCAP_ASSIGN_OR_RETURN(job->original,
                               LoadStage({first}, job->stage->fps(), blame, spec.figure));
    }
    const int total = std::max(job->stage->frames(), job->original ? job->original->frames() : 0);
    spec::FrameRange wanted = spec.output.frames;
    if (spec.output.still) wanted = spec::FrameRange{*spec.output.still, *spec.output.still + 1};
    *blame = spec::Blame{spec.output.still ? "frame" : "frames"};
    MOCAP_ASSIGN_OR_RETURN(job->range, wanted.Resolve(total));
    if (spec.output.chunk) {
        *blame = spec::Blame{"chunk"};
        MOCAP_ASSIGN_OR_RETURN(job->range, ChunkRange(spec, job->stage->fps(), job->range));
        if (job->range.begin == job->range.end) return {};  // an empty part: no sink
    }
    if (spec.output.contact_sheet || !spec.output.at_s.empty()) {
        *blame = spec::Blame{spec.output.at_s.empty() ? "contact_sheet" : "at"};
        MOCAP_ASSIGN_OR_RETURN(job->sink,
                               OpenContactSheet(spec, *job->stage, job->range, &job->picks));
        return {};
    }
    *blame = spec::Blame{};
    video::ConfigureFfmpegLog(spec.output.verbose);
    MOCAP_ASSIGN_OR_RETURN(job->sink, OpenSink(spec, job->stage->fps(), job->count()));
    return {};
}

// The settings of each view's renderer (a viewport's size, the sky and floor images loaded).
core::Expected<render::RenderSettings> ViewSettings(const RenderJob& job) {
    const spec::RenderSpec& spec = *job.spec;
    const bool linear = job.sink->wants_linear();
    if (linear && (spec.output.side_by_side || spec.output.burn_in || spec.output.labels)) {
        const char* what = spec.output.side_by_side ? "--side-by-side"
                           : spec.output.burn_in    ? "--burn-in"
                                                    : "--labels";
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("{} needs an 8-bit output (expected .png, .jpg, .tif or a "
                                       "video, not .exr)",
                                       what));
    }
    MOCAP_ASSIGN_OR_RETURN(render::RenderSettings settings, MakeRenderSettings(spec, linear));
    if (job.original) settings.width /= 2;
    return settings;
}

// The GL context's views: one per viewport, each with its own renderer.
core::Expected<void> MakeViews(RenderJob* job, const render::RenderSettings& settings,
                               std::FILE* log) {
    const spec::RenderSpec& spec = *job->spec;
    if (spec.output.verbose && log) fmt::print(log, "{}\n", job->sink->Describe());
    for (scene::Stage* s : {job->original ? &*job->original : nullptr, &*job->stage}) {
        if (!s) continue;
        MOCAP_ASSIGN_OR_RETURN(View view, MakeView(spec, settings, *s));
        job->views.push_back(std::move(view));
    }
    if (spec.output.burn_in || spec.output.labels || job->original) {
        MOCAP_ASSIGN_OR_RETURN(job->labels, io::GetImageBackend());
    }
    return {};
}

// Whether each frame is one view's 8-bit pixels alone: no second view, no caption drawn over
// it (then RenderOneView renders it, on any render thread).
// Known before the views are made (MakeViews makes one per stage, and loads the labels'
// fonts for exactly these settings).
bool SingleView(const RenderJob& job) {
    const spec::OutputSpec& output = job.spec->output;
    return !job.original && !output.burn_in && !output.labels && !job.sink->wants_linear();
}

// Output frame k of a single view into `slot`; for a sink that keeps the previous frame, only
// what changed since slot->previous.
core::Expected<void> RenderOneView(View& view, io::FrameSink& sink, int k,
                                   pipeline::FrameSlot* slot) {
    if (!sink.accepts_changes()) return view.Render(k, &slot->rgba, nullptr);
    MOCAP_ASSIGN_OR_RETURN(slot->changed, view.RenderChanged(k, &slot->rgba, slot->previous));
    return {};
}

core::Expected<void> RenderFrame(RenderJob& job, int k, pipeline::FrameSlot* slot) {
    if (job.sink->wants_linear()) return job.views[0].Render(k, nullptr, &slot->linear);
    if (SingleView(job)) return RenderOneView(job.views[0], *job.sink, k, slot);
    if (job.views.size() == 1) {
        MOCAP_TRY(job.views[0].Render(k, &slot->rgba, nullptr));
    } else {
        for (View& v : job.views) MOCAP_TRY(v.Render(k, &v.image, nullptr));
        JoinSideBySide(job.views[0].image, job.views[1].image, &slot->rgba);
    }
    if (!job.labels) return {};
    if (job.spec->output.labels) {
        int x_offset = 0;
        for (View& v : job.views) {
            MOCAP_TRY(DrawActorLabels(v, x_offset, *job.labels, &slot->rgba));
            x_offset += slot->rgba.width() / static_cast<int>(job.views.size());
        }
    }
    return BurnIn(*job.spec, *job.stage, job.original ? &*job.original : nullptr, k, *job.labels,
                  &slot->rgba);
}

// The output may not be the scene file (under any name: a link, `./s.toml`): a failed write
// would leave it intact, but a finished one would replace it. The sinks check the other inputs.
core::Expected<void> CheckNotScene(const spec::RenderSpec& spec) {
    return core::CheckNotAnInput(spec.output.path, spec.scene_files);
}

// `render` on the command line: SKELETON MOTION or SCENE.toml, then the table's flags.
struct RenderArgs {
    std::string first;   // a skeleton, or a scene file
    std::string motion;  // empty with a scene file
    std::optional<spec::FlagReader> flags;
};

// The spec: the scene file's settings (if one is named), then the flags over them; `given`
// receives where each value came from.
core::Expected<spec::RenderSpec> BuildSpec(const RenderArgs& args,
                                           std::vector<spec::Origin>* given_out) {
    spec::RenderSpec spec;
    std::vector<spec::Origin>& given = *given_out;
    if (spec::IsTomlPath(args.first)) {
        if (!args.motion.empty()) {
            return core::Error(core::ErrorKind::kUsage,
                               "render SCENE.toml takes no motion file (the scene names it)");
        }
        MOCAP_TRY(spec::ReadSceneFile(args.first, &spec, &given));
    } else if (args.motion.empty() && !bvh::IsBvhPath(args.first)) {
        return core::Error(core::ErrorKind::kUsage,
                           "render needs SKELETON.asf MOTION.amc, CLIP.bvh or SCENE.toml");
    } else {
        spec.actors.front().skeleton_path = args.first;
        spec.actors.front().motion_path = args.motion;
    }
    MOCAP_TRY(args.flags->Apply({&spec, &spec.actors.front()}, &given));
    spec::ApplyLookPreset(&spec, given);
    MOCAP_TRY(spec::CheckGiven(spec, given));
    if (spec.output.path.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "render needs -o OUT (or [output] path in the scene)");
    }
    return spec;
}

}  // namespace

core::Expected<gl::Context*> RenderResources::ContextFor(gl::Backend backend) {
    if (!context || backend != asked_backend) {
        companion.reset();
        context.reset();
        // On up to three cores the pipeline's own threads (two rendering, one encoding) keep
        // them busy: llvmpipe then rasterizes in the thread that draws, not in threads of its
        // own that each pass wakes and waits for (measured: docs/performance.md). Read when
        // the first context of a backend is made; a value in the environment wins.
        if (core::UsableCores() <= 3) setenv("LP_NUM_THREADS", "0", 0);
        MOCAP_ASSIGN_OR_RETURN(context, gl::Context::Create({backend, 4, 5}));
        asked_backend = backend;
    }
    return context.get();
}

core::Expected<gl::Context*> RenderResources::CompanionContext() {
    if (companion) {
        MOCAP_TRY(companion->MakeCurrent());
    } else {
        MOCAP_ASSIGN_OR_RETURN(
            companion, gl::Context::Create({gl::CompanionBackend(context->backend()), 4, 5}));
    }
    return companion.get();
}

core::Expected<RenderOutcome> RenderWith(RenderResources* resources, const spec::RenderSpec& spec,
                                         std::span<const spec::Origin> given, std::FILE* log,
                                         std::FILE* out) {
    MOCAP_TRY(CheckNotScene(spec));
    // From before the output's temporary file is made (PrepareJob opens the sink): a signal
    // while the contexts and views are made stops the run at its first frame, and the sink
    // removes the file.
    pipeline::InterruptGuard interrupt_guard;
    RenderJob job;
    spec::Blame blame;
    auto prepared = PrepareJob(spec, &job, &blame);
    if (prepared && spec.camera.kind == scene::CameraRig::Kind::kLookAt) {
        // A lookat eye or target left to its default, the clip's centre, may meet the other.
        blame = spec::Blame{spec.camera.eye ? "eye" : "target"};
        prepared = scene::CheckRig(
            spec.camera, scene::ClipBounds(job.stage->actor(0).skeleton, job.stage->actor(0).clip));
    }
    if (!prepared) {
        const bool blamed = !blame.key.empty() || blame.step >= 0;
        return blamed && prepared.error().kind() == core::ErrorKind::kUsage
                   ? spec::LocateBlame(prepared.error(), blame, given)
                   : prepared.error();
    }
    const scene::StageActor& first = job.stage->actor(0);
    RenderOutcome outcome{0, job.range.begin,       job.stage->frames(),   job.stage->fps(), 0,
                          0, first.clip.duration(), first.warp_description};
    if (!job.sink) return outcome;  // an empty chunk (empty_chunk_ok)
    MOCAP_ASSIGN_OR_RETURN(gl::Context * context, resources->ContextFor(spec.quality.backend));
    if (spec.output.verbose && log) {
        fmt::print(log, "gl: {} backend, {} ({})\n", spec::Name(context->backend()),
                   context->renderer(), context->version());
    }
    // The second render thread's context and view are made on a thread of their own, at the
    // same time as the first view here and its first frames (a failure there leaves one render
    // thread).
    MOCAP_ASSIGN_OR_RETURN(const render::RenderSettings settings, ViewSettings(job));
    std::future<core::Expected<std::unique_ptr<SecondRenderThread>>> second_made;
    if (RenderThreadsFor(spec, SingleView(job), job.count(), *context) > 1) {
        second_made = std::async(std::launch::async, SecondRenderThread::Make, resources, context,
                                 std::cref(spec), std::cref(settings), *job.stage);
    }
    MOCAP_TRY(MakeViews(&job, settings, log));
    const bool quiet = spec.actors.front().load.quiet;
    PrintBallReleases(*job.stage, quiet, log);
    pipeline::PipelineOptions options;
    // The second render thread joins the frames once its view is made (the first renders
    // meanwhile); `second` is set then, and read once the pipeline has returned.
    std::unique_ptr<SecondRenderThread> second;
    std::optional<core::Error> second_failed;
    if (second_made.valid()) {
        options.extra_workers.push_back(JoinWhenMade(
            std::move(second_made),
            [&](View& view, int k, pipeline::FrameSlot* slot) {
                return RenderOneView(view, *job.sink, k, slot);
            },
            &second, &second_failed));
        // Two render threads on two cores write the frames themselves (see PipelineOptions).
        options.write_on_render_threads = core::UsableCores() <= 2;
    }
    pipeline::ProgressLine progress(log, !quiet);
    options.progress = [&](int done, int total) { progress.Update(done, total); };
    options.interrupted = [] { return pipeline::InterruptGuard::received(); };
    auto stats = pipeline::RunFramePipeline(
        job.count(), [&](int i) { return job.frame_at(i); },
        [&](int k, pipeline::FrameSlot* slot) { return RenderFrame(job, k, slot); }, job.sink.get(),
        options);
    progress.Finish();
    if (spec.output.verbose && log) {
        if (second_failed) fmt::print(log, "one render thread: {}\n", second_failed->message());
        fmt::print(
            log, "render threads: {}{}\n", second ? 2 : 1,
            second ? fmt::format(" (the second on {}, {})", spec::Name(second->context().backend()),
                                 second->context().renderer())
                   : "");
    }
    if (!stats) return stats.error();
    if (!quiet && log) PrintSummary(log, spec, *stats);
    if (spec.output.json && out) {
        double readback_s = 0;
        for (const View& v : job.views) readback_s += v.renderer->readback_cpu_seconds();
        if (second) readback_s += second->readback_cpu_seconds();
        PrintJsonSummary(out, spec, job.stage->fps(), *stats, job.sink->bytes_written(),
                         CpuPerFrame(*stats, readback_s, job.sink->StageCpuSeconds()));
    }
    outcome.frames = stats->frames;
    outcome.seconds = stats->seconds;
    outcome.bytes = job.sink->bytes_written();
    return outcome;
}

core::Expected<void> RunRender(const spec::RenderSpec& spec, std::span<const spec::Origin> given,
                               std::FILE* log, std::FILE* out) {
    RenderResources resources;
    MOCAP_TRY(RenderWith(&resources, spec, given, log, out));
    return {};
}

Command AddRenderCommand(CLI::App* app) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = app->add_subcommand(
        "render",
        "Render the motion offscreen (OpenGL 4.5 core on OSMesa) to a video or image files; "
        "`render SCENE.toml [flags]` reads the settings from a scene file, flags overriding it");
    cmd->add_option("skeleton", args->first, "ASF skeleton file, a BVH clip, or a SCENE.toml")
        ->required();
    cmd->add_option("motion", args->motion, "AMC motion file (not with a BVH or a scene file)");
    args->flags.emplace(cmd, spec::kRenderCommand);
    return {cmd, [args]() -> core::Expected<int> {
                std::vector<spec::Origin> given;
                MOCAP_ASSIGN_OR_RETURN(const spec::RenderSpec spec, BuildSpec(*args, &given));
                MOCAP_TRY(RunRender(spec, given, stderr, stdout));
                return 0;
            }};
}

}  // namespace mocap::app
