// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/stage.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "anim/forward_kinematics.h"
#include "anim/sampling.h"

namespace mocap::app {
namespace {

// Linear albedos for actors without a colour, in order: terracotta, teal, gold, violet.
const Eigen::Vector3f kPalette[] = {
    {0.85f, 0.36f, 0.20f}, {0.12f, 0.50f, 0.55f}, {0.80f, 0.60f, 0.12f}, {0.45f, 0.28f, 0.70f}};
const Eigen::Vector3f kGhostColor{0.55f, 0.68f, 0.90f};
const Eigen::Vector3f kBallColor{0.80f, 0.78f, 0.10f};

math::Quat Heading(const ActorPlacement& p) {
    return math::Quat(Eigen::AngleAxisd(math::DegToRad(p.heading_deg), math::Vec3::UnitY()));
}

// Fills `world` with the actor at source time s, placed on the stage, and returns the centre of
// its ball there (zero without one). The flight is computed from the unplaced pose and placed
// with it: placement turns and moves the whole actor, the ball's path included.
math::Vec3 PoseAt(const anim::Skeleton& skeleton, const anim::Clip& clip,
                  const std::optional<sim::BallFlight>& ball, const ActorPlacement& p, double s,
                  anim::LocalPose* local, anim::WorldPose* world) {
    anim::SampleClip(skeleton, clip, s, local);
    anim::ForwardKinematics(skeleton, *local, world);
    math::Vec3 centre = ball ? ball->Position(s, *world) : math::Vec3::Zero();
    if (p.heading_deg == 0.0 && p.offset_m.isZero()) return centre;
    const math::Quat turn = Heading(p);
    for (auto& position : world->positions) position = turn * position + p.offset_m;
    for (auto& orientation : world->orientations) orientation = turn * orientation;
    return ball ? math::Vec3(turn * centre + p.offset_m) : centre;
}

}  // namespace

core::Expected<Stage> Stage::Load(std::vector<ActorOptions> actors, double default_fps) {
    if (actors.empty()) return core::Error(core::ErrorKind::kUsage, "the scene has no actor");
    Stage stage;
    for (std::size_t i = 0; i < actors.size(); ++i) {
        ActorOptions& o = actors[i];
        auto loaded = LoadActor(o.asf_path, o.amc_path, o.load);
        if (!loaded) return loaded.error();
        // Every actor runs on the first actor's output clock.
        WarpOptions warp_options = o.warp;
        if (i > 0) warp_options.output_fps = stage.fps_;
        auto warp = ResolveWarp(warp_options, *loaded->clip, default_fps);
        if (!warp) return warp.error();
        if (i == 0) stage.fps_ = warp->fps;
        Actor a{std::move(o), std::move(*loaded), std::move(*warp), {}, {}, {}, {}};
        a.style.color = a.options.look.color.value_or(
            a.options.unwarped ? kGhostColor : kPalette[i % std::size(kPalette)]);
        auto ball = MakeBallFlight(a.options.ball, a.loaded.skeleton, *a.loaded.clip);
        if (!ball) return ball.error();
        a.ball = std::move(*ball);
        a.local = anim::LocalPose(a.loaded.skeleton);
        a.world = anim::WorldPose(a.loaded.skeleton);
        if (a.options.unwarped) {
            // A ghost plays its clip in real time: source time = output time.
            a.warp.map = anim::TimeMap::Identity(a.loaded.clip->duration());
            a.warp.frames = a.warp.map.FrameCount(stage.fps_);
            a.warp.description = "unwarped";
        }
        stage.frames_ = std::max(stage.frames_, a.warp.frames);
        stage.actors_.push_back(std::move(a));
    }
    return stage;
}

const std::string& Stage::warp_description(int i) const { return actors_[i].warp.description; }

double Stage::SourceTime(int i, int k) const { return actors_[i].warp.map.Map(k / fps_); }

scene::Bounds Stage::Bounds(bool with_balls) const {
    scene::Bounds box;
    bool first = true;
    auto extend = [&](const math::Vec3& p) {
        if (first) box.min = box.max = p;
        first = false;
        box.Extend(p);
    };
    for (const Actor& a : actors_) {
        const scene::Bounds clip_box = scene::ClipBounds(a.loaded.skeleton, *a.loaded.clip);
        const math::Quat turn = Heading(a.options.look.placement);
        for (int corner = 0; corner < 8; ++corner) {
            const math::Vec3 c((corner & 1) ? clip_box.max.x() : clip_box.min.x(),
                               (corner & 2) ? clip_box.max.y() : clip_box.min.y(),
                               (corner & 4) ? clip_box.max.z() : clip_box.min.z());
            extend(turn * c + a.options.look.placement.offset_m);
        }
        if (!with_balls || !a.ball) continue;
        // The ball's path, sampled at the source frames.
        anim::LocalPose local(a.loaded.skeleton);
        anim::WorldPose world(a.loaded.skeleton);
        const math::Vec3 r = math::Vec3::Constant(a.options.ball.params.radius_m);
        for (int f = 0; f < a.loaded.clip->num_frames(); ++f) {
            const math::Vec3 p =
                PoseAt(a.loaded.skeleton, *a.loaded.clip, a.ball, a.options.look.placement,
                       f / a.loaded.clip->fps(), &local, &world);
            extend(p - r);
            extend(p + r);
        }
    }
    box.min.y() = std::min(box.min.y(), 0.0);
    return box;
}

void Stage::Build(int k, scene::FrameScene* scene) {
    scene->capsules.clear();
    for (int i = 0; i < size(); ++i) {
        Actor& a = actors_[i];
        const math::Vec3 ball =
            PoseAt(a.loaded.skeleton, *a.loaded.clip, a.ball, a.options.look.placement,
                   SourceTime(i, k), &a.local, &a.world);
        const std::size_t first = scene->capsules.size();
        scene::BuildActorGeometry(a.loaded.skeleton, a.world, a.style, &scene->capsules);
        if (a.ball) {
            const Eigen::Vector3f c = ball.cast<float>();
            const float r = static_cast<float>(a.options.ball.params.radius_m);
            scene->capsules.push_back({c, c, r, kBallColor, 0.6f});
        }
        if (a.options.look.opacity < 1.0f) {
            for (std::size_t c = first; c < scene->capsules.size(); ++c) {
                scene->capsules[c].opacity = a.options.look.opacity;
            }
        }
    }
}

void Stage::PrintBallReleases(std::FILE* log) const {
    const auto warped = std::count_if(actors_.begin(), actors_.end(),
                                      [](const Actor& a) { return !a.options.unwarped; });
    for (const Actor& a : actors_) {
        if (a.ball && !a.options.load.quiet && !a.options.unwarped) {
            if (warped > 1) fmt::print(log, "{}: ", a.options.look.name);
            PrintBallRelease(*a.ball, *a.loaded.clip, log);
        }
    }
}

}  // namespace mocap::app
