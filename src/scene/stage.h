// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Stage: the actors of one render, each with its own skeleton, clip, clock (a time map), look
// (colour, opacity), placement (offset and heading on the floor) and ball, sharing one output
// clock. Build(k) turns output frame k into the frame's capsules: actor i shows its clip at
// source time map_i(k / fps), placed, so every frame is a pure function of k. An actor whose
// map ends before the others holds its last pose. Actor 0 is the one the camera rigs follow.
// The Stage owns its actors' data; it reads no files (app/stage_loader.h builds one from specs).
#pragma once

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "anim/clip.h"
#include "anim/pose.h"
#include "anim/skeleton.h"
#include "anim/time_map.h"
#include "scene/camera.h"
#include "scene/frame_scene.h"
#include "scene/trails.h"
#include "sim/ball.h"

namespace mocap::scene {

// Where an actor stands: its motion turned by `heading_deg` about the vertical (+y) through the
// world origin, then moved by `offset_m` (metres).
struct Placement {
    math::Vec3 offset_m = math::Vec3::Zero();
    double heading_deg = 0.0;
};

// One actor, ready to pose.
struct StageActor {
    StageActor(anim::Skeleton s, anim::Clip c) : skeleton(std::move(s)), clip(std::move(c)) {}

    std::string name;  // for messages
    anim::Skeleton skeleton;
    anim::Clip clip;
    anim::TimeMap map;             // output time -> this actor's source time
    int frames = 0;                // output frames the map spans at the stage's fps
    std::string warp_description;  // "speed 0.25", "none", "unwarped"
    std::optional<sim::BallFlight> ball;
    Placement placement;
    ActorStyle style;       // colours by side
    Overlay overlay;        // trails and contact marks (none by default)
    float opacity = 1.0f;   // < 1: translucent, no shadow
    bool unwarped = false;  // a ghost or an original: source time = output time
};

// The linear albedo of actor `index` when it asks for none.
Eigen::Vector3f DefaultActorColor(int index, bool unwarped);

class Stage {
  public:
    // `actors` must not be empty; `fps` is the output rate they all run on.
    Stage(std::vector<StageActor> actors, double fps);

    int frames() const { return frames_; }
    double fps() const { return fps_; }
    int size() const { return static_cast<int>(actors_.size()); }
    const StageActor& actor(int i) const { return actors_[i].data; }
    // Actor i's source time at output frame k.
    double SourceTime(int i, int k) const;

    // The box every placed actor's joints pass through over its clip (floor included); with
    // `with_balls`, also every ball's path, landing included.
    Bounds PlacedBounds(bool with_balls) const;

    // Calls `visit` with every placed actor's joint positions at output frame k (no balls).
    // These use the same scratch poses as Build.
    void JointPositions(int k, const std::function<void(const math::Vec3&)>& visit);
    // Calls `visit` with actor i's placed joint positions at its source time `source_s`.
    void ActorJointPositions(int i, double source_s,
                             const std::function<void(const math::Vec3&)>& visit);

    // Actor i's placed joint positions in the frame Build made last.
    std::span<const math::Vec3> BuiltJoints(int i) const { return actors_[i].world.positions; }
    // The joint a label of actor i goes above: its head (anim::FindBodyPart), or -1 for none.
    int HeadJoint(int i) const { return actors_[i].head; }

    // Replaces `scene->capsules` with output frame k's actors, balls and overlays (trails and
    // contact marks, after all the actors).
    void Build(int k, FrameScene* scene);

  private:
    // Appends actor i's trails and contact marks at its source time `source_s`.
    void AppendOverlay(int i, double source_s, FrameScene* scene);

    struct Actor {
        StageActor data;
        anim::LocalPose local;  // scratch poses, reused every frame
        anim::WorldPose world;
        ActorBody body;  // radii and colours per bone, from the skeleton and style
        int head = -1;   // anim::FindBodyPart's head, or -1
        // Scratch for the overlay (apart from `world`, which holds the frame's pose): its poses,
        // source times, and the joint positions at each.
        anim::LocalPose overlay_local;
        anim::WorldPose overlay_world;
        std::vector<double> overlay_times;
        std::vector<std::vector<math::Vec3>> overlay_positions;
    };
    std::vector<Actor> actors_;
    double fps_ = 30.0;
    int frames_ = 0;
};

}  // namespace mocap::scene
