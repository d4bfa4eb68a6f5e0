// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The ball (DESIGN.md §4): held by a bone until a release at a *source* time, then ballistic in
// source time with the hand's release velocity, under gravity, optionally bouncing on the floor
// and finally resting on it. Because the flight is a function of source time s, at output time t
// the ball is at Position(TimeMap(t)): every warp shows the same arc, slow motion just samples
// it more densely.
//
// Held point: the middle of the holding bone (between its start, the parent's end, and its end)
// plus `offset` in the bone's axis frame.
//
// Automatic release, when no time is given: the ball leaves the hand when the hand decelerates,
// along its direction of motion, clearly faster than gravity alone would slow a free ball
// ((a - g)·v̂ < -g/2) for 40 ms in a row; the search starts at the frame whose hand velocity
// would carry a released ball farthest before it lands (the throwing push), which excludes the
// follow-through, where the hand is fastest but moving down. On the CMU shoot clip this finds
// the hand-marked release frame (126); on the demo throw, the generator's (221).
#pragma once

#include <optional>
#include <string>

#include "anim/clip.h"
#include "anim/pose.h"
#include "anim/skeleton.h"
#include "core/expected.h"
#include "math/rotation.h"

namespace mocap::sim {

// Bounds BallParams must stay within (BallParams::Validate); settings tables reuse the numbers.
inline constexpr double kMaxBallRadius = 10.0;   // metres
inline constexpr double kMaxGravity = 1000.0;    // m/s²
inline constexpr double kMaxRestitution = 0.99;  // below 1, so the bounces die out

// What the ball is and how it flies: the holding bone, where on it, its size, the release and the
// physics after it. A plain value; BallFlight::Create checks it against a skeleton and clip.
struct BallParams {
    std::string bone = "rfingers";           // the holding bone
    math::Vec3 offset = math::Vec3::Zero();  // metres, in the bone's axis frame
    double radius_m = 0.11;                  // metres, 0 < r <= kMaxBallRadius
    // Source time of the release in seconds; nullopt: found automatically (see above).
    std::optional<double> release_s;
    bool never_release = false;  // held for the whole clip
    double gravity = 9.81;       // m/s², pulling toward -y; 0..kMaxGravity
    double restitution = 0.0;    // bounce: vertical speed kept per bounce, 0 (no bounce) ..
                                 // kMaxRestitution
    double floor_y = 0.0;        // metres; the ball's centre rests at floor_y + radius

    // Checks what can be checked without the skeleton or the clip. Fails (kUsage, no location;
    // the message names the quantity, e.g. "ball radius 20 m is outside 0..10 m (...)") on:
    //  - a radius that is not in (0, kMaxBallRadius] metres (NaN included);
    //  - gravity outside 0..kMaxGravity m/s²;
    //  - restitution outside 0..kMaxRestitution;
    //  - an offset that is not finite.
    core::Expected<void> Validate() const;
};

struct Release {
    double source_s = 0;     // source seconds
    math::Vec3 position;     // metres (world)
    math::Vec3 velocity;     // metres per source second
    bool automatic = false;  // found by the rule above rather than given
};

class BallFlight {
  public:
    // Resolves the bone and the release. Fails (kUsage) when:
    //  - the parameters fail BallParams::Validate();
    //  - the bone does not exist (the message lists the skeleton's hand bones);
    //  - the release time is outside the clip.
    static core::Expected<BallFlight> Create(const anim::Skeleton& skeleton, const anim::Clip& clip,
                                             const BallParams& params);

    // The ball's centre at source time `s`, given the world pose at that same time (used while
    // the ball is held; ignored after the release).
    math::Vec3 Position(double s, const anim::WorldPose& pose_at_s) const;

    // The held point for a pose.
    math::Vec3 HeldPosition(const anim::WorldPose& pose) const;

    const std::optional<Release>& release() const { return release_; }
    const BallParams& params() const { return params_; }
    int bone() const { return bone_; }

  private:
    struct Arc {
        double t0 = 0;  // seconds after the release when this arc starts
        math::Vec3 p0, v0;
    };
    BallParams params_;
    int bone_ = -1;
    int parent_ = -1;
    std::optional<Release> release_;
    std::vector<Arc> arcs_;     // free flight pieces, in order; empty when never released
    double rest_t_ = 0;         // seconds after the release when the ball comes to rest
    math::Vec3 rest_position_;  // where it rests (floor contact)
    bool comes_to_rest_ = false;
};

// Names of the skeleton's bones that look like hands (hand, finger, thumb, wrist), for errors.
std::string HandBoneNames(const anim::Skeleton& skeleton);

}  // namespace mocap::sim
