// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The time-warp flags shared by `joints`, `warp` (and later `render`), their parsing, and their
// resolution into an anim::TimeMap for one clip.
//
// Flags apply to output time in the order given on the command line (the first sees output time;
// the last yields clip time): `--speed 0.5 --loop 1:2` loops the 1-2 s range at half speed.
//   --speed K        s = K t (0.25 = four times slower; negative plays backwards from the end)
//   --reverse        plays the clip backwards
//   --resample N     exactly N output frames spanning the whole clip (frame i -> i (M-1)/(N-1))
//   --keys SPEC      piecewise linear t0:s0,t1:s1,... (seconds, or frames with an f suffix: t at
//                    the output rate, s at the source rate); non-monotone s allowed
//   --loop A:B[xN]   repeats source range [A, B) N times (default 2)
//   --pingpong A:B[xN]  plays [A, B] forward then back, N times (default 1)
//   --duration T     output length in seconds (default: what the warps imply)
//   --outside clamp|loop  what past the clip's ends shows (default clamp: hold the end frame)
//   --fps F          output frame rate
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "anim/clip.h"
#include "anim/time_map.h"

namespace CLI {
class App;
}

namespace mocap::app {

struct WarpOptions {
    std::vector<anim::WarpStep> steps;  // command-line order
    std::optional<double> output_fps;
    std::optional<double> duration;
    anim::OutsidePolicy outside = anim::OutsidePolicy::kClamp;
};

// Registers the warp flags on a subcommand. Collect() reads them back after parsing, in
// command-line order.
class WarpFlags {
  public:
    void AddTo(CLI::App* cmd);
    core::Expected<WarpOptions> Collect() const;

  private:
    CLI::App* group_ = nullptr;  // the option group holding the flags (owned by the command)
    double fps_ = 0;
    double duration_ = 0;
    std::string outside_ = "clamp";
};

// Parsers for the flag values, each failing with a kUsage error that names the flag.
core::Expected<anim::TimeValue> ParseTimeValue(std::string_view text, std::string_view flag);
core::Expected<anim::WarpStep> ParseKeys(std::string_view text);
core::Expected<anim::WarpStep> ParseRangeStep(std::string_view text, anim::WarpStep::Kind kind);

// A warp resolved for one clip: the map, the output rate and the number of output frames.
struct ResolvedWarp {
    anim::TimeMap map;
    double fps = 0;
    int frames = 0;
    std::string description;  // "speed 0.5, loop 1:2 x2", or "none"
};

// Largest output accepted, in frames (a day at 120 fps).
inline constexpr int kMaxOutputFrames = 24 * 3600 * 120;

// `default_fps` applies when the options give no --fps.
core::Expected<ResolvedWarp> ResolveWarp(const WarpOptions& options, const anim::Clip& clip,
                                         double default_fps);

}  // namespace mocap::app
