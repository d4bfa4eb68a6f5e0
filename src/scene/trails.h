// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Trails and foot contacts: what a frame shows of the motion around it. A trail is the path of
// a joint over the last `window_s` seconds of its actor's source time, drawn as a thin
// translucent round cone per step; a contact mark is a footprint (a flat stroke from heel to
// toe on the floor) at each step where the foot is planted. Both fade with age. The steps lie
// on a fixed grid of source time (OverlayStep), plus the frame's own time, so a still, a
// contact sheet cell and a video frame of the same source time show the same thing: the overlay
// is a pure function of the source time.
//
// The contact rule: at a step, a foot is planted when its toe tip is within
// kToeContactHeight of the floor (y = 0) and moving slower than kContactSpeed, or its heel (the
// ankle joint) is within kHeelContactHeight and slower than kContactSpeed; heights and speeds
// are fractions of the skeleton's size (its standing height), per second for speeds, measured
// over one step (kOverlayStepS for windows up to 16 s).
#pragma once

#include <string>
#include <vector>

#include "anim/skeleton.h"
#include "core/expected.h"
#include "math/rotation.h"
#include "scene/frame_scene.h"

namespace mocap::scene {

inline constexpr double kOverlayStepS = 1.0 / 30.0;
inline constexpr int kMaxOverlaySteps = 480;

// The grid's step for a window of `window_s` source seconds: kOverlayStepS, or coarser so that
// a window holds at most kMaxOverlaySteps steps.
double OverlayStep(double window_s);
inline constexpr double kToeContactHeight = 0.035;
inline constexpr double kHeelContactHeight = 0.065;
inline constexpr double kContactSpeed = 0.35;

struct TrailJoint {
    int joint = 0;  // index into a WorldPose's positions (0: the root)
    Eigen::Vector3f color{0, 0, 0};
};

struct Foot {
    int heel = 0, toe = 0;  // joints: the ankle and the toe tip
    Eigen::Vector3f color{0, 0, 0};
};

// One actor's trails and contact marks.
struct Overlay {
    std::vector<TrailJoint> trails;
    std::vector<Foot> feet;  // empty: no contact marks
    double window_s = 1.0;   // source seconds
    double size_m = 1.75;    // the skeleton's size: scales radii, contact heights and speeds

    bool empty() const { return trails.empty() && feet.empty(); }
};

// The source times an overlay samples at source time `s`, newest first: s, then the grid times
// below it down to s - window_s, none below 0.
void OverlayTimes(double s, double window_s, std::vector<double>* out);

// The opacity of a mark `age_s` seconds old in a window of `window_s`: 0.85 new, fading to 0.
float AgeOpacity(double age_s, double window_s);

// Whether a point at `now` that was at `before` `dt_s` seconds earlier is planted: within
// `height_m` of the floor and slower than `speed_mps`.
bool Planted(const math::Vec3& now, const math::Vec3& before, double dt_s, double height_m,
             double speed_mps);

// The overlay's capsules for the joint positions `positions[i]` at `times[i]` (newest first,
// from OverlayTimes), each a span of a WorldPose's positions; appended to `out`, translucent.
void AppendOverlay(const Overlay& overlay, const std::vector<double>& times,
                   const std::vector<std::vector<math::Vec3>>& positions,
                   std::vector<Capsule>* out);

// The joints a trail of `name` follows in `skeleton`: a part (root, hands, feet, head,
// left-hand, right-hand, left-foot, right-foot), or the bone of that exact name. Fails (kUsage)
// naming what was expected when none is found.
core::Expected<std::vector<int>> TrailJoints(const anim::Skeleton& skeleton,
                                             const std::string& name);

// An actor's overlay: trails of `trail_bones` (TrailJoints) over `window_s` source seconds, and
// with `contacts` the marks of both feet (anim::FindBodyPart's; the heel is the shin's end),
// each coloured by its side in `style` (central joints a darker centre colour).
core::Expected<Overlay> MakeOverlay(const anim::Skeleton& skeleton, const ActorStyle& style,
                                    const std::vector<std::string>& trail_bones, double window_s,
                                    bool contacts);

}  // namespace mocap::scene
