// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The text forms of time values and warp steps, as flags and scene files write them:
//   speed     K        s = K t (0.25 = four times slower; negative plays backwards from the end)
//   reverse            plays the clip backwards
//   resample  N        exactly N output frames spanning the whole clip (frame i -> i (M-1)/(N-1))
//   keys      SPEC     piecewise linear t0:s0,t1:s1,... (seconds, or frames with an f suffix: t at
//                      the output rate, s at the source rate); non-monotone s allowed
//   loop      A:B[xN]  repeats source range [A, B) N times (default 2)
//   pingpong  A:B[xN]  plays [A, B] forward then back, N times (default 1)
// Steps apply to output time in the order given: the first sees output time, the last yields
// clip time. Parse failures are kUsage errors in the warp's words, without a location.
#pragma once

#include <string_view>

#include "anim/time_map.h"
#include "core/expected.h"

namespace mocap::spec {

// "1.5" (seconds) or "180f" (frames). `what` names the value in errors ("release", "keys").
core::Expected<anim::TimeValue> ParseTimeValue(std::string_view text, std::string_view what);

// One step of `kind` from its text (kReverse takes none).
core::Expected<anim::WarpStep> ParseStep(anim::WarpStep::Kind kind, std::string_view text);

// Largest output accepted, in frames (a day at 120 fps).
inline constexpr int kMaxOutputFrames = 24 * 3600 * 120;

}  // namespace mocap::spec
