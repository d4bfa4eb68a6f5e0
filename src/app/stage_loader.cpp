// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/stage_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "anim/body_parts.h"
#include "app/actor_loader.h"
#include "spec/warp_text.h"

namespace mocap::app {

core::Expected<ResolvedWarp> ResolveWarp(const spec::WarpSpec& spec, const anim::Clip& clip,
                                         double default_fps) {
    ResolvedWarp warp;
    warp.fps = spec.output_fps.value_or(default_fps);
    MOCAP_ASSIGN_OR_RETURN(warp.map, anim::TimeMap::Build(spec.steps, clip.duration(), clip.fps(),
                                                          warp.fps, spec.outside, spec.duration_s));
    const double frames = std::floor(warp.map.output_duration() * warp.fps + 1e-9 * warp.fps) + 1;
    if (frames > spec::kMaxOutputFrames) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("the output would have {:.0f} frames (the limit is {})",
                                       frames, spec::kMaxOutputFrames));
    }
    warp.frames = warp.map.FrameCount(warp.fps);
    for (const anim::WarpStep& step : spec.steps) {
        if (!warp.description.empty()) warp.description += ", ";
        warp.description += step.Describe();
    }
    if (warp.description.empty()) warp.description = "none";
    return warp;
}

core::Expected<std::optional<sim::BallFlight>> MakeBallFlight(const spec::BallSpec& ball,
                                                              const anim::Skeleton& skeleton,
                                                              const anim::Clip& clip) {
    if (!ball.On()) return std::optional<sim::BallFlight>();
    sim::BallParams params = ball.params;
    // The default holding bone is CMU's; another naming scheme's right hand stands in for it.
    if (params.bone == sim::BallParams{}.bone && skeleton.Find(params.bone) < 0) {
        const int hand = anim::FindBodyPart(skeleton, anim::BodyPart::kRightHand);
        if (hand >= 0) params.bone = skeleton.bone(hand).name;
    }
    switch (ball.release.kind) {
        case spec::ReleaseSpec::Kind::kAuto:
            break;
        case spec::ReleaseSpec::Kind::kNever:
            params.never_release = true;
            break;
        case spec::ReleaseSpec::Kind::kAt:
            params.release_s = ball.release.at.Seconds(clip.fps());
            break;
    }
    MOCAP_ASSIGN_OR_RETURN(sim::BallFlight flight, sim::BallFlight::Create(skeleton, clip, params));
    return std::optional<sim::BallFlight>(std::move(flight));
}

void PrintBallRelease(const sim::BallFlight& ball, const anim::Clip& clip, std::FILE* log) {
    if (!log) return;
    const auto& r = ball.release();
    if (!r) {
        fmt::print(log, "ball: held by {} throughout\n", ball.params().bone);
        return;
    }
    fmt::print(log, "ball: released at source frame {:.4g} ({:.4f} s) at {:.2f} m/s{}\n",
               r->source_s * clip.fps(), r->source_s, r->velocity.norm(),
               r->automatic ? ", found automatically (--release T sets it, --release never "
                              "keeps it held)"
                            : "");
    // A throw is faster than this: a slow automatic release means the clip is not a throw, or
    // its rate or scale is off.
    constexpr double kPlausibleReleaseMps = 1.0;
    if (r->automatic && r->velocity.norm() < kPlausibleReleaseMps) {
        fmt::print(log,
                   "warning: the release found is slow ({:.2f} m/s, under {:g} m/s): check "
                   "--source-fps and --scale, or set --release T or --no-ball\n",
                   r->velocity.norm(), kPlausibleReleaseMps);
    }
}

int FailingStep(const spec::WarpSpec& warp, const anim::Clip& clip, double fps) {
    // Build resolves from the clip outward, so the culprit is the outermost step whose suffix
    // (it and the steps inside it) fails while the suffix inside it does not.
    const std::span<const anim::WarpStep> steps(warp.steps);
    for (int k = static_cast<int>(steps.size()) - 1; k >= 0; --k) {
        if (!anim::TimeMap::Build(steps.subspan(static_cast<std::size_t>(k)), clip.duration(),
                                  clip.fps(), fps, warp.outside)) {
            return k;
        }
    }
    return -1;
}

namespace {

// One actor from its spec, on an output clock of `fps` (or, for the first, `default_fps` unless
// its warp names a rate).
core::Expected<scene::StageActor> LoadStageActor(const spec::ActorSpec& spec, int index, double fps,
                                                 bool quiet, spec::Blame* blame) {
    spec::LoadSpec load = spec.load;
    load.quiet = load.quiet || quiet;
    MOCAP_ASSIGN_OR_RETURN(LoadedActor loaded,
                           LoadActor(spec.skeleton_path, spec.motion_path, load));
    spec::WarpSpec warp_spec = spec.warp;
    if (index > 0) warp_spec.output_fps = fps;
    auto resolved = ResolveWarp(warp_spec, *loaded.clip, fps);
    if (!resolved) {
        const int step = FailingStep(warp_spec, *loaded.clip, warp_spec.output_fps.value_or(fps));
        if (step >= 0) *blame = spec::Blame{"", index, step};
        return resolved.error();
    }
    ResolvedWarp warp = std::move(*resolved);
    scene::StageActor a(std::move(loaded.skeleton), std::move(*loaded.clip));
    a.name = spec.look.name.empty() ? spec.MotionFile() : spec.look.name;
    auto ball = MakeBallFlight(spec.ball, a.skeleton, a.clip);
    if (!ball) {
        const bool bone_known = a.skeleton.Find(spec.ball.params.bone) >= 0;
        *blame = spec::Blame{bone_known ? "release" : "ball_bone", index, -1};
        return ball.error();
    }
    a.ball = std::move(*ball);
    a.map = std::move(warp.map);
    a.frames = warp.frames;
    a.warp_description = warp.description;
    if (spec.unwarped) {
        // A ghost plays its clip in real time: source time = output time.
        a.map = anim::TimeMap::Identity(a.clip.duration());
        a.frames = a.map.FrameCount(warp.fps);
        a.warp_description = "unwarped";
    }
    a.placement = spec.look.placement;
    // A colour asked for is the whole actor's; else the actor's own with tinted limbs (ghosts
    // and originals stay one pale colour).
    const float tint = spec.look.color || spec.unwarped ? 0.0f : spec.look.tint;
    a.style = scene::TintedStyle(
        spec.look.color.value_or(scene::DefaultActorColor(index, spec.unwarped)), tint);
    a.opacity = spec.look.opacity;
    a.unwarped = spec.unwarped;
    return a;
}

// The actor's trails and contact marks, as `figure` asks (scene/trails.h).
core::Expected<scene::Overlay> MakeOverlay(const spec::FigureSpec& figure,
                                           const scene::StageActor& a, spec::Blame* blame) {
    if (!figure.trail && !figure.contacts) return scene::Overlay{};
    const std::vector<std::string> none;
    auto overlay =
        scene::MakeOverlay(a.skeleton, a.style, figure.trail ? figure.trail->bones : none,
                           figure.trail ? figure.trail->seconds : 1.0, figure.contacts);
    if (!overlay) *blame = spec::Blame{"trail"};
    return overlay;
}

}  // namespace

core::Expected<scene::Stage> LoadStage(const std::vector<spec::ActorSpec>& actors,
                                       double default_fps, spec::Blame* blame,
                                       const spec::FigureSpec& figure) {
    spec::Blame ignored;
    if (!blame) blame = &ignored;
    if (actors.empty()) return core::Error(core::ErrorKind::kUsage, "the scene has no actor");
    const bool quiet = actors.front().load.quiet;
    std::vector<scene::StageActor> loaded;
    double fps = actors.front().warp.output_fps.value_or(default_fps);
    for (std::size_t i = 0; i < actors.size(); ++i) {
        MOCAP_ASSIGN_OR_RETURN(scene::StageActor a,
                               LoadStageActor(actors[i], static_cast<int>(i), fps, quiet, blame));
        if (a.opacity >= 1.0f && !a.unwarped) {
            MOCAP_ASSIGN_OR_RETURN(a.overlay, MakeOverlay(figure, a, blame));
        }
        loaded.push_back(std::move(a));
    }
    return scene::Stage(std::move(loaded), fps);
}

void PrintBallReleases(const scene::Stage& stage, bool quiet, std::FILE* log) {
    if (quiet || !log) return;
    int warped = 0;
    for (int i = 0; i < stage.size(); ++i) warped += stage.actor(i).unwarped ? 0 : 1;
    for (int i = 0; i < stage.size(); ++i) {
        const scene::StageActor& a = stage.actor(i);
        if (!a.ball || a.unwarped) continue;
        if (warped > 1) fmt::print(log, "{}: ", a.name);
        PrintBallRelease(*a.ball, a.clip, log);
    }
}

}  // namespace mocap::app
