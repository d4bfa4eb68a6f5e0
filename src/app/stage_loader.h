// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// From specs to a scene::Stage: each actor's files loaded (app/actor_loader.h), its warp
// resolved into a time map for its clip, its ball's flight worked out, its look applied.
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "anim/clip.h"
#include "anim/skeleton.h"
#include "scene/stage.h"
#include "sim/ball.h"
#include "spec/render_spec.h"
#include "spec/settings_table.h"

namespace mocap::app {

// A warp resolved for one clip: the map, the output rate and the number of output frames.
struct ResolvedWarp {
    anim::TimeMap map;
    double fps = 0;
    int frames = 0;
    std::string description;  // "speed 0.5, loop 1:2 x2", or "none"
};

// `default_fps` applies when the spec gives no output rate. Fails (kUsage) on a step that does
// not fit the clip, or an output over spec::kMaxOutputFrames frames.
core::Expected<ResolvedWarp> ResolveWarp(const spec::WarpSpec& warp, const anim::Clip& clip,
                                         double default_fps);

// The flight for this clip, or nullopt when the ball is off (spec::BallSpec::On). When the
// default holding bone (CMU's `rfingers`) is not in the skeleton, the right hand found by name
// holds it; with none found, an asked-for ball is an error naming the bone.
core::Expected<std::optional<sim::BallFlight>> MakeBallFlight(const spec::BallSpec& ball,
                                                              const anim::Skeleton& skeleton,
                                                              const anim::Clip& clip);

// One line saying where the ball leaves the hand (source frame and time, speed, found or
// given), or that it stays held. Printed once the run is set up, so errors stay one line.
void PrintBallRelease(const sim::BallFlight& ball, const anim::Clip& clip, std::FILE* log);

// Loads every actor and resolves its warp and ball. The output rate is the first actor's
// (`default_fps` unless it asks for one); every actor runs on it. `-q` on the first actor
// silences every actor.
// On a failure that a setting of an actor is to blame for (a warp step that does not fit the
// clip, the ball's bone or release, a trail's bone), `blame` (when not null) says which.
// `figure` adds trails and contact marks to every solid actor (not to ghosts).
core::Expected<scene::Stage> LoadStage(const std::vector<spec::ActorSpec>& actors,
                                       double default_fps, spec::Blame* blame = nullptr,
                                       const spec::FigureSpec& figure = {});

// The index of the first step, counting from the clip outward, that makes `warp` fail against
// `clip` (the one TimeMap::Build reports), or -1 when the steps alone all fit.
int FailingStep(const spec::WarpSpec& warp, const anim::Clip& clip, double fps);

// "ball: released at ..." for each warped actor with a ball, unless `quiet`; prefixed with the
// actor's name when several actors are warped.
void PrintBallReleases(const scene::Stage& stage, bool quiet, std::FILE* log);

}  // namespace mocap::app
