// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/ball_options.h"

#include <fmt/format.h>

#include "app/cli_checks.h"
#include "app/warp_options.h"

namespace mocap::app {

void AddBallFlags(CLI::App* cmd, BallOptions* ball, std::vector<double>* offset) {
    cmd->add_option("--ball-bone", ball->params.bone, "Bone holding the ball (at its middle)")
        ->capture_default_str();
    cmd->add_option("--ball-offset", *offset,
                    "Ball offset X,Y,Z in metres from the bone's middle, in the bone's frame")
        ->delimiter(',')
        ->expected(3);
    cmd->add_option("--ball-radius", ball->params.radius_m, "Ball radius in metres")
        ->check(mocap::app::Finite())
        ->capture_default_str();
    cmd->add_option("--release", ball->release,
                    "Release at a source time: seconds (2.1) or source frames (252f); auto "
                    "finds it from the hand's motion, never keeps the ball held")
        ->capture_default_str();
    cmd->add_option("--gravity", ball->params.gravity, "Gravity in m/s^2 after the release")
        ->check(mocap::app::Finite())
        ->capture_default_str();
    cmd->add_option("--bounce", ball->params.restitution,
                    "Floor bounce restitution 0..<1 (0: the ball stops where it lands)")
        ->check(mocap::app::Finite())
        ->capture_default_str();
}

void CollectBallOffset(const std::vector<double>& offset, BallOptions* ball) {
    if (offset.size() == 3) ball->params.offset = math::Vec3(offset[0], offset[1], offset[2]);
}

core::Expected<std::optional<sim::BallFlight>> MakeBallFlight(const BallOptions& options,
                                                              const anim::Skeleton& skeleton,
                                                              const anim::Clip& clip) {
    if (!options.enabled) return std::optional<sim::BallFlight>();
    sim::BallParams params = options.params;
    if (options.release == "never") {
        params.never_release = true;
    } else if (options.release != "auto") {
        auto time = ParseTimeValue(options.release, "--release");
        if (!time) return time.error();
        params.release_s = time->Seconds(clip.fps());
    }
    auto flight = sim::BallFlight::Create(skeleton, clip, params);
    if (!flight) return flight.error();
    return std::optional<sim::BallFlight>(std::move(*flight));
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
}

}  // namespace mocap::app
