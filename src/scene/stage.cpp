// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "scene/stage.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "anim/body_parts.h"
#include "anim/forward_kinematics.h"
#include "anim/sampling.h"

namespace mocap::scene {
namespace {

const Eigen::Vector3f kBallColor{0.80f, 0.78f, 0.10f};

math::Quat Heading(const Placement& p) {
    return math::Quat(Eigen::AngleAxisd(math::DegToRad(p.heading_deg), math::Vec3::UnitY()));
}

// Fills `world` with the actor at source time s, placed on the stage, and returns the centre of
// its ball there (zero without one). The flight is computed from the unplaced pose and placed
// with it: placement turns and moves the whole actor, the ball's path included.
math::Vec3 PoseAt(const anim::Skeleton& skeleton, const anim::Clip& clip,
                  const std::optional<sim::BallFlight>& ball, const Placement& p, double s,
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

Eigen::Vector3f DefaultActorColor(int index, bool unwarped) {
    // Clay, teal, gold, violet; ghosts and originals pale blue.
    static const Eigen::Vector3f kPalette[] = {
        {0.55f, 0.53f, 0.50f}, {0.12f, 0.50f, 0.55f}, {0.80f, 0.60f, 0.12f}, {0.45f, 0.28f, 0.70f}};
    static const Eigen::Vector3f kGhostColor{0.55f, 0.68f, 0.90f};
    return unwarped ? kGhostColor : kPalette[index % std::size(kPalette)];
}

Stage::Stage(std::vector<StageActor> actors, double fps) : fps_(fps) {
    CHECK(!actors.empty());
    for (StageActor& data : actors) {
        frames_ = std::max(frames_, data.frames);
        anim::LocalPose local(data.skeleton);
        anim::WorldPose world(data.skeleton);
        const int head = anim::FindBodyPart(data.skeleton, anim::BodyPart::kHead);
        ActorBody body = MakeActorBody(data.skeleton, data.style);
        anim::LocalPose overlay_local(data.skeleton);
        anim::WorldPose overlay_world(data.skeleton);
        actors_.push_back(Actor{std::move(data),
                                std::move(local),
                                std::move(world),
                                std::move(body),
                                head,
                                std::move(overlay_local),
                                std::move(overlay_world),
                                {},
                                {}});
    }
}

double Stage::SourceTime(int i, int k) const { return actors_[i].data.map.Map(k / fps_); }

Bounds Stage::PlacedBounds(bool with_balls) const {
    Bounds box;
    bool first = true;
    auto extend = [&](const math::Vec3& p) {
        if (first) box.min = box.max = p;
        first = false;
        box.Extend(p);
    };
    for (const Actor& actor : actors_) {
        const StageActor& a = actor.data;
        const Bounds clip_box = ClipBounds(a.skeleton, a.clip);
        const math::Quat turn = Heading(a.placement);
        for (int corner = 0; corner < 8; ++corner) {
            const math::Vec3 c((corner & 1) ? clip_box.max.x() : clip_box.min.x(),
                               (corner & 2) ? clip_box.max.y() : clip_box.min.y(),
                               (corner & 4) ? clip_box.max.z() : clip_box.min.z());
            extend(turn * c + a.placement.offset_m);
        }
        if (!with_balls || !a.ball) continue;
        // The ball's path, sampled at the source frames.
        anim::LocalPose local(a.skeleton);
        anim::WorldPose world(a.skeleton);
        const math::Vec3 r = math::Vec3::Constant(a.ball->params().radius_m);
        for (int f = 0; f < a.clip.num_frames(); ++f) {
            const math::Vec3 p =
                PoseAt(a.skeleton, a.clip, a.ball, a.placement, f / a.clip.fps(), &local, &world);
            extend(p - r);
            extend(p + r);
        }
    }
    box.min.y() = std::min(box.min.y(), 0.0);
    return box;
}

void Stage::ActorJointPositions(int i, double source_s,
                                const std::function<void(const math::Vec3&)>& visit) {
    Actor& actor = actors_[i];
    const StageActor& a = actor.data;
    PoseAt(a.skeleton, a.clip, std::nullopt, a.placement, source_s, &actor.local, &actor.world);
    for (const math::Vec3& p : actor.world.positions) visit(p);
}

void Stage::JointPositions(int k, const std::function<void(const math::Vec3&)>& visit) {
    for (int i = 0; i < size(); ++i) ActorJointPositions(i, SourceTime(i, k), visit);
}

void Stage::Build(int k, FrameScene* scene) {
    scene->capsules.clear();
    for (int i = 0; i < size(); ++i) {
        Actor& actor = actors_[i];
        const StageActor& a = actor.data;
        const math::Vec3 ball = PoseAt(a.skeleton, a.clip, a.ball, a.placement, SourceTime(i, k),
                                       &actor.local, &actor.world);
        const std::size_t first = scene->capsules.size();
        BuildActorGeometry(a.skeleton, actor.world, actor.body, &scene->capsules);
        if (a.ball) {
            const Eigen::Vector3f c = ball.cast<float>();
            const float r = static_cast<float>(a.ball->params().radius_m);
            scene->capsules.push_back({c, c, r, kBallColor, 0.6f});
        }
        if (a.opacity < 1.0f) {
            for (std::size_t c = first; c < scene->capsules.size(); ++c) {
                scene->capsules[c].opacity = a.opacity;
            }
        }
    }
    for (int i = 0; i < size(); ++i) AppendOverlay(i, SourceTime(i, k), scene);
}

void Stage::AppendOverlay(int i, double source_s, FrameScene* scene) {
    Actor& actor = actors_[i];
    const StageActor& a = actor.data;
    if (a.overlay.empty()) return;
    OverlayTimes(source_s, a.overlay.window_s, &actor.overlay_times);
    actor.overlay_positions.resize(actor.overlay_times.size());
    for (std::size_t j = 0; j < actor.overlay_times.size(); ++j) {
        PoseAt(a.skeleton, a.clip, std::nullopt, a.placement, actor.overlay_times[j],
               &actor.overlay_local, &actor.overlay_world);
        actor.overlay_positions[j].assign(actor.overlay_world.positions.begin(),
                                          actor.overlay_world.positions.end());
    }
    scene::AppendOverlay(a.overlay, actor.overlay_times, actor.overlay_positions, &scene->capsules);
}

}  // namespace mocap::scene
