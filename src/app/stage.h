// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Stage: the actors of one render, each with its own skeleton, motion, clock (time warp), look
// (colour, opacity), placement (offset and heading on the floor) and ball, sharing one output
// clock. Build(k) turns output frame k into the frame's capsules: actor i shows its clip at
// source time warp_i(k / fps), placed, so every frame is a pure function of k. An actor whose
// warp ends before the others holds its last pose. Actor 0 is the one the camera rigs follow.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/actor_loader.h"
#include "app/ball_options.h"
#include "app/warp_options.h"
#include "scene/camera.h"
#include "scene/frame_scene.h"
#include "sim/ball.h"

namespace mocap::app {

// Where an actor stands: its motion turned by `heading_deg` about the vertical (+y) through the
// world origin, then moved by `offset_m` (metres).
struct ActorPlacement {
    math::Vec3 offset_m = math::Vec3::Zero();
    double heading_deg = 0.0;
};

// How an actor looks and where it stands.
struct ActorLook {
    std::string name;                      // for messages; default: the motion file
    std::optional<Eigen::Vector3f> color;  // linear albedo; default: a colour per actor
    float opacity = 1.0f;                  // < 1: translucent, no shadow
    ActorPlacement placement;
};

// One actor as the user describes it (scene file [[actor]], or the command line for one).
struct ActorOptions {
    std::string asf_path;
    std::string amc_path;
    LoadOptions load;
    WarpOptions warp;
    BallOptions ball;
    ActorLook look;
    bool unwarped = false;  // ghost: plays the clip at source time = output time
};

class Stage {
  public:
    // Loads every actor and resolves its warp and ball. The output rate is the first actor's
    // (default 30 fps); the output lasts as long as the longest actor's warp.
    static core::Expected<Stage> Load(std::vector<ActorOptions> actors, double default_fps);

    int frames() const { return frames_; }
    double fps() const { return fps_; }
    int size() const { return static_cast<int>(actors_.size()); }
    const anim::Skeleton& skeleton(int i) const { return actors_[i].loaded.skeleton; }
    const anim::Clip& clip(int i) const { return *actors_[i].loaded.clip; }
    const ActorOptions& options(int i) const { return actors_[i].options; }
    const std::optional<sim::BallFlight>& ball(int i) const { return actors_[i].ball; }
    // Actor i's warp, described ("speed 0.25", "none"; "unwarped" for a ghost).
    const std::string& warp_description(int i) const;
    // Actor i's source time at output frame k.
    double SourceTime(int i, int k) const;

    // The box every placed actor's joints pass through over its clip (floor included); with
    // `with_balls`, also every ball's path, landing included.
    scene::Bounds Bounds(bool with_balls) const;

    // Replaces `scene->capsules` with output frame k's actors and balls.
    void Build(int k, scene::FrameScene* scene);

    // "ball: released at ..." for each actor with a ball (unless its options are quiet).
    void PrintBallReleases(std::FILE* log) const;

  private:
    struct Actor {
        ActorOptions options;
        LoadedActor loaded;
        ResolvedWarp warp;
        scene::ActorStyle style;
        std::optional<sim::BallFlight> ball;
        anim::LocalPose local;
        anim::WorldPose world;
    };
    std::vector<Actor> actors_;
    double fps_ = 30.0;
    int frames_ = 0;
};

}  // namespace mocap::app
