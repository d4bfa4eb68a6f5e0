// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The ball's command-line flags, shared by `render` and `joints`: --ball-bone, --ball-offset,
// --ball-radius, --release, --gravity, --bounce (the on/off flag differs per command: on by
// default for render, off for joints). Resolved against a clip into a sim::BallFlight.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "anim/clip.h"
#include "anim/skeleton.h"
#include "core/expected.h"
#include "sim/ball.h"

namespace mocap::app {

struct BallOptions {
    bool enabled = true;
    sim::BallParams params;        // bone, offset, radius, gravity, restitution
    std::string release = "auto";  // auto, never, seconds ("2.1") or source frames ("252f")

    static BallOptions Off() {
        BallOptions off;
        off.enabled = false;
        return off;
    }
};

// Adds the shared flags (not the on/off flag) to `cmd`, writing into `ball`. `offset` receives
// --ball-offset X,Y,Z; pass it to Collect after parsing.
void AddBallFlags(CLI::App* cmd, BallOptions* ball, std::vector<double>* offset);
// Copies a parsed --ball-offset into `ball`.
void CollectBallOffset(const std::vector<double>& offset, BallOptions* ball);

// The flight for this clip, or nullopt when the ball is off.
core::Expected<std::optional<sim::BallFlight>> MakeBallFlight(const BallOptions& options,
                                                              const anim::Skeleton& skeleton,
                                                              const anim::Clip& clip);

// One line saying where the ball leaves the hand (source frame and time, speed, found or
// given), or that it stays held. Printed once the run is set up, so errors stay one line.
void PrintBallRelease(const sim::BallFlight& ball, const anim::Clip& clip, std::FILE* log);

}  // namespace mocap::app
