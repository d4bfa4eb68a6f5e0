// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Render-only cost per frame of the built-in demo throw (OSMesa/llvmpipe): FK, scene building,
// the GL passes and readback; no image encoding. Prints the median over repetitions of CPU
// milliseconds per frame (process CPU time, all llvmpipe threads included) and wall-clock fps.
// Thread count comes from LP_NUM_THREADS (see bench/render_bench).
// With `encode` it instead renders FRAMES frames once into memory and times only their video
// encoding (VideoSink: swscale + libx264 veryfast CRF 20 + MP4 muxing, as `render -o x.mp4`),
// printing wall-clock fps (see bench/video_bench). With `follow` the camera is the follow rig
// (it moves every frame without turning, so the floor is drawn again in full over the kept sky)
// instead of the fixed fit.
// With `report` the figure has the report look (--look report: trails and contact marks).
// With `passes` it also prints each pass's CPU milliseconds and fragment shader invocations per
// frame (RenderSettings::profile_passes: the GL work is finished after every pass, so the
// total is a little above the plain run's; the passes' shares are what it is for). The CPU is
// this thread's: run it with LP_NUM_THREADS=0, so that llvmpipe rasterises in it too.
//
//   render_benchmark WIDTH HEIGHT AA [FRAMES] [REPETITIONS] [encode] [follow] [report] [passes]
// $MOCAP_BENCH_ASF and $MOCAP_BENCH_AMC replace the demo throw with another clip;
// $MOCAP_BENCH_SOURCE_FPS reads it at that frame rate (as render --source-fps; default 120);
// $MOCAP_BENCH_SHADER_DIR loads the GLSL from a folder (as render --shader-dir), to time a change.
// AA: analytic, msaa2, msaa4, msaa8 or none (as render --aa).
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "gl/context.h"
#include "render/renderer.h"
#include "scene/frame_scene.h"
#include "scene/framing.h"
#include "spec/settings_table.h"
#include "video/ffmpeg_log.h"
#include "video/video_sink.h"

namespace {

double CpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double Median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    using namespace mocap;
    if (argc < 4) {
        std::fprintf(stderr, "usage: render_benchmark WIDTH HEIGHT AA [FRAMES] [REPETITIONS]\n");
        return 2;
    }
    const int width = std::atoi(argv[1]), height = std::atoi(argv[2]);
    const std::optional<render::Antialiasing> aa = spec::AntialiasingNamed(argv[3]);
    if (!aa) {
        std::fprintf(stderr, "unknown AA %s (see mocap-render settings: [output] aa)\n", argv[3]);
        return 2;
    }
    const int frames = argc > 4 ? std::atoi(argv[4]) : 30;
    const int repetitions = argc > 5 ? std::atoi(argv[5]) : 5;
    const char* asf = std::getenv("MOCAP_BENCH_ASF");
    const char* amc = std::getenv("MOCAP_BENCH_AMC");
    auto raw = acclaim::ReadAsfFile(asf ? asf : MOCAP_DATA_DIR "/skeleton.asf");
    auto skeleton = anim::BuildSkeleton(*raw, raw->DefaultScale());
    auto motion = acclaim::ReadAmcFile(amc ? amc : MOCAP_DATA_DIR "/throw.amc", *raw);
    // $MOCAP_BENCH_SOURCE_FPS reads the clip at that rate (as render --source-fps).
    const char* source_fps = std::getenv("MOCAP_BENCH_SOURCE_FPS");
    const double clip_fps = source_fps ? std::atof(source_fps) : anim::kDefaultSourceFps;
    if (!(clip_fps > 0)) {
        std::fprintf(stderr, "MOCAP_BENCH_SOURCE_FPS=%s: expected frames a second above 0\n",
                     source_fps);
        return 2;
    }
    auto clip = anim::BuildClip(*skeleton, *motion, clip_fps);
    auto context = gl::Context::Create({gl::Backend::kOsMesa, 4, 5});
    if (!context) {
        std::fprintf(stderr, "%s\n", context.error().ToString().c_str());
        return 5;
    }
    const std::vector<std::string> words(argv + std::min(argc, 6), argv + argc);
    auto has_word = [&](const char* word) {
        return std::find(words.begin(), words.end(), word) != words.end();
    };
    render::RenderSettings settings;
    settings.profile_passes = has_word("passes");
    settings.width = width;
    settings.height = height;
    settings.antialiasing = *aa;
    if (const char* dir = std::getenv("MOCAP_BENCH_SHADER_DIR")) settings.shader_dir = dir;
    auto renderer = render::Renderer::Create(settings);
    if (!renderer) {
        std::fprintf(stderr, "%s\n", renderer.error().ToString().c_str());
        return 5;
    }
    const double aspect = static_cast<double>(width) / height;
    scene::CameraRig rig;
    if (has_word("follow")) rig.kind = scene::CameraRig::Kind::kFollow;
    // The cameras as `render` plans them (scene/framing.h), on a stage of the clip unwarped.
    scene::StageActor actor(*skeleton, *clip);
    actor.map = anim::TimeMap::Identity(clip->duration());
    actor.frames = actor.map.FrameCount(30.0);
    // The default look, or with `report` the report preset's: full tints, the white sky, and
    // trails of the root, hands and feet over a second with contact marks.
    const bool report = has_word("report");
    actor.style = scene::TintedStyle(scene::DefaultActorColor(0, false),
                                     report ? 1.0f : spec::LookSpec().tint);
    if (report) {
        auto overlay =
            scene::MakeOverlay(*skeleton, actor.style, {"root", "hands", "feet"}, 1.0, true);
        if (!overlay) std::exit(5);
        actor.overlay = std::move(*overlay);
    }
    std::vector<scene::StageActor> actors;
    actors.push_back(std::move(actor));
    scene::Stage stage(std::move(actors), 30.0);
    const scene::Framing framing = scene::Framing::Plan(stage, rig, aspect);
    scene::FrameScene scene;
    scene.floor_center = framing.box().center();
    if (report) scene.sky = scene::SkyPreset::kWhite;
    core::Image image;
    auto render_frame = [&](int k) {
        stage.Build(k, &scene);
        framing.Place(k, &scene);  // as render does
        if (!(*renderer)->Render(scene, &image)) std::exit(5);
    };
    render_frame(0);  // warm-up: shader compilation
    (*renderer)->ClearPassCosts();
    if (has_word("encode")) {
        std::vector<core::Image> rendered;
        for (int k = 0; k < frames; ++k) {
            render_frame(30 + k);
            rendered.push_back(image);
        }
        video::ConfigureFfmpegLog(false);
        video::VideoSettings video;
        video.width = width;
        video.height = height;
        const std::string path =
            std::string(std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp") +
            "/mocap_encode_benchmark.mp4";
        std::vector<double> fps;
        for (int r = 0; r < repetitions; ++r) {
            const auto wall0 = std::chrono::steady_clock::now();
            auto sink = video::VideoSink::Open(path, video);
            if (!sink) {
                std::fprintf(stderr, "%s\n", sink.error().ToString().c_str());
                return 4;
            }
            for (const core::Image& frame : rendered) {
                io::Frame f;
                f.rgba = frame.view();
                if (!(*sink)->Write(f)) return 4;
            }
            if (!(*sink)->Finish()) return 4;
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
            fps.push_back(frames / wall);
        }
        std::remove(path.c_str());
        std::printf(
            "%dx%d encode-only (libx264 veryfast crf 20, mp4): %.1f fps (median of %d x %d "
            "frames)\n",
            width, height, Median(fps), repetitions, frames);
        return 0;
    }
    std::vector<double> cpu_ms, fps;
    for (int r = 0; r < repetitions; ++r) {
        const double cpu0 = CpuSeconds();
        const auto wall0 = std::chrono::steady_clock::now();
        for (int k = 0; k < frames; ++k) render_frame(30 + k);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
        cpu_ms.push_back((CpuSeconds() - cpu0) * 1000.0 / frames);
        fps.push_back(frames / wall);
    }
    const char* threads = std::getenv("LP_NUM_THREADS");
    std::printf(
        "%dx%d aa %s, LP_NUM_THREADS=%s: %.1f CPU-ms/frame, %.1f fps (median of %d x %d "
        "frames) [%s]\n",
        width, height, argv[3], threads ? threads : "default", Median(cpu_ms), Median(fps),
        repetitions, frames, (*context)->renderer().c_str());
    const int profiled = (*renderer)->profiled_frames();
    for (const render::PassCost& pass : (*renderer)->pass_costs()) {
        std::printf("  %-15s %6.3f CPU-ms/frame, %8.0f fragment shader invocations/frame\n",
                    pass.name.c_str(), pass.cpu_s * 1000.0 / profiled, pass.fragments / profiled);
    }
    return 0;
}
