// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Scene files for `render SCENE.toml`: the same settings as the command line, in TOML (toml++).
// Every key is optional except actor.skeleton and actor.motion; paths are relative to the scene
// file. A flag given on the command line overrides the file's key. Unknown keys and wrong types
// are errors at FILE:LINE:COL. Keys (defaults as for the flags; see README.md):
//
//   [actor]   skeleton = "a.asf"   motion = "a.amc"   name = "thrower"   scale = 0.0564
//             source_fps = 120     ball = true   ball_bone = "rfingers"   ball_radius = 0.11
//             release = "auto"|"never"|2.1|"252f"   gravity = 9.81   bounce = 0.0
//             color = "#d9603b"    opacity = 1.0   offset = [x, y, z]   heading = 0 (deg)
//             warp = [ { speed = 0.25 }, ... ]  (this actor's own steps, as in [warp])
//   [[actor]] the same keys, once per actor (up to kMaxSceneActors); flags set the first
//   [ghost]   enabled = true   offset = [x, y, z]   opacity = 0.35
//   [output]  path = "frames/%04d.png"   width = 1280   height = 720   fps = 30
//             frames = "0:90"  |  frame = 55   aa = "analytic"|"msaa4"|...   shadow_map = 512
//             crf = 20   preset = "veryfast"   gop = 60   lossless = false   encoder_threads = 0
//             side_by_side = false   burn_in = false   contact_sheet = "4x3"   at = [0.5, 1.8]
//   [camera]  rig = "fit"|"orbit"|"follow"|"lookat"   azimuth = 35   elevation = 12
//             distance = 4.0   fov = 35   eye = [x, y, z]   target = [x, y, z]
//   [sky]     preset = "day"|"dusk"|"studio"   image = "pano.exr" | "cubemap_folder"
//             lighting = "day"  (the preset lighting an image sky)
//   [floor]   image = "wood.png"   tile = 2.0  (metres)
//   [gl]      backend = "osmesa"|"egl"|"auto"
//   [warp]    steps = [ { speed = 0.25 }, { reverse = true }, { resample = 600 },
//                       { keys = "0:0,2:1.5" }, { loop = "1:2x3" }, { pingpong = "0:1" } ]
//             duration = 10.0   outside = "clamp"|"loop"
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "app/commands.h"

namespace mocap::app {

// Fills `options` from the scene file at `path`, skipping every setting whose command-line flag
// `given(flag)` reports as set (so flags win). `path` is taken by value: it may be a field of
// `options` that this overwrites. Warp steps from the file apply before those
// already in `options` (the command line's).
core::Expected<void> LoadSceneFile(std::string path,
                                   const std::function<bool(const char* flag)>& given,
                                   RenderCommandOptions* options);

// Most actors in one scene (each costs a clip in memory and its capsules per frame).
inline constexpr std::size_t kMaxSceneActors = 16;

// Largest scene file read (a scene is a few hundred bytes; this bounds the parser's memory).
inline constexpr std::uint64_t kMaxSceneFileBytes = std::uint64_t{1} << 20;

// LoadSceneFile on the file's text: `path` names the file in errors and is the base of relative
// paths. For tests and the fuzzer.
core::Expected<void> ParseSceneText(std::string_view text, std::string path,
                                    const std::function<bool(const char* flag)>& given,
                                    RenderCommandOptions* options);

}  // namespace mocap::app
