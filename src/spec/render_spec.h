// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// RenderSpec: everything one render is asked to do, as typed values: the actors, the output,
// the camera, the sky and floor, the quality and the video encoding. It is the one input of
// `render` and the row type of batch manifests. Front ends fill it (spec/flag_reader.h from
// the command line, spec/scene_reader.h from a TOML scene); every setting they know is declared
// once, in spec/settings_table.h, which also says where in this struct it lands.
//
// The defaults are the member initialisers below: the table prints them (help, docs/settings.md)
// by reading a default-constructed spec, so they are written nowhere else. `std::optional` marks a
// value whose absence means something ("derive it": the world scale from the ASF's units, the
// camera distance from the clip's box).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "anim/time_map.h"
#include "bvh/bvh_parser.h"
#include "gl/context.h"
#include "render/renderer.h"
#include "scene/camera.h"
#include "scene/frame_scene.h"
#include "scene/stage.h"
#include "sim/ball.h"
#include "spec/frame_range.h"
#include "video/video_sink.h"

namespace mocap::spec {

// How the motion files are read.
struct LoadSpec {
    std::optional<double> scale;   // metres per file length unit; nullopt: 0.0254/L
                                   // from the ASF's `:units length L`
    std::optional<double> height;  // standing height (m) the rest pose is scaled to; over scale
    // Frames per second of the motion; nullopt: a BVH's `Frame Time`, else kDefaultSourceFps
    // (an AMC stores no rate; CMU captures at 120).
    std::optional<double> source_fps;
    // Which axis of a BVH file is up (ASF/AMC are always Y up); kAuto: guessed from the rest pose.
    bvh::UpAxis up = bvh::UpAxis::kAuto;
    bool quiet = false;  // no warnings, no progress line, no summary line
};

// An actor's clock: the warp steps (output side first) and the output rate and length.
struct WarpSpec {
    std::vector<anim::WarpStep> steps;
    std::optional<double> output_fps;  // nullopt: the command's default (render 30, else source)
    std::optional<double> duration_s;  // nullopt: what the steps imply
    anim::OutsidePolicy outside = anim::OutsidePolicy::kClamp;
};

// When the ball leaves the hand.
struct ReleaseSpec {
    enum class Kind { kAuto, kNever, kAt };
    Kind kind = Kind::kAuto;  // kAuto: the peak of the hand's speed (see sim/ball.h)
    anim::TimeValue at;       // kAt: source seconds, or source frames
};

// The ball is off unless asked for: `ball = true` (--ball), or any other ball setting given (its
// bone, offset, radius, release, gravity or bounce), unless `ball = false` (--no-ball) says no.
struct BallSpec {
    std::optional<bool> enabled;  // ball / --ball / --no-ball, when given
    bool configured = false;      // another ball setting was given
    bool On() const { return enabled.value_or(configured); }
    sim::BallParams params;
    ReleaseSpec release;
};

// How an actor looks.
struct LookSpec {
    std::string name;                      // for messages and captions; default: the motion file
    std::optional<Eigen::Vector3f> color;  // linear albedo of the whole actor; default: a
                                           // colour per actor, limbs tinted by side
    float tint =
        0.7f;  // how far (0..1) left and right limbs move to their tints (scene/frame_scene.h)
    float opacity = 1.0f;  // < 1: translucent, casts no shadow
    scene::Placement placement;
};

// One actor: a skeleton and a motion, how to read them, its clock, its ball and its look.
struct ActorSpec {
    std::string skeleton_path;  // .asf, or a .bvh (skeleton and motion in one)
    std::string motion_path;    // .amc (info takes none; empty with a BVH)
    // The file the motion is read from: the AMC, or the BVH.
    const std::string& MotionFile() const {
        return motion_path.empty() ? skeleton_path : motion_path;
    }
    LoadSpec load;
    WarpSpec warp;
    BallSpec ball;
    LookSpec look;
    bool unwarped = false;  // plays the clip at source time = output time (ghosts, originals)
};

struct OutputSpec {
    std::string path;  // video (.mp4 .mkv .mov .webm), frame pattern, or one image
    int width = 1280;  // pixels
    int height = 720;
    FrameRange frames;            // output frames, half-open
    std::optional<int> still;     // one output frame (replaces `frames`)
    std::optional<Chunk> chunk;   // only part K of N of `frames`, cut on GOP boundaries
    bool empty_chunk_ok = false;  // (batch) a chunk with no frames writes nothing, not an error
    std::optional<std::pair<int, int>> contact_sheet;  // {columns, rows}
    std::vector<double> at_s;   // contact sheet of the frames at these output times (s)
    bool side_by_side = false;  // two viewports: the first actor unwarped | the stage
    bool burn_in = false;       // caption every frame: clip, frame, times, warp
    bool labels = false;        // each actor's name above its head
    bool json = false;          // a JSON summary on standard output
    bool verbose = false;       // report the GL renderer and the encoder settings
};

struct QualitySpec {
    render::Antialiasing antialiasing = render::Antialiasing::kAnalytic;
    int shadow_map_size = 512;  // texels per side, fitted to the casters
    gl::Backend backend = gl::Backend::kOsMesa;
    std::string shader_dir;  // load GLSL from here instead of the embedded copies
    // Threads that render frames, each with a GL context of its own (the second on the
    // companion backend, gl::CompanionBackend): 0 (auto) two with llvmpipe on two or more
    // cores and no cap on the address space, else one; at most kMaxRenderThreads. More than one
    // only where a frame is one view of 8-bit pixels (not side by side, with labels or a burn-in,
    // or OpenEXR).
    int render_threads = 0;
};
inline constexpr int kMaxRenderThreads = 2;

// The sky: a preset, or an image (an equirectangular panorama file or a folder of six cubemap
// faces) lit by the `lighting` preset's sun and ambient.
struct SkySpec {
    scene::SkyPreset preset = scene::SkyPreset::kDay;
    std::string image;  // empty: the preset's analytic sky
    scene::SkyPreset lighting = scene::SkyPreset::kDay;
};

struct FloorSpec {
    std::string image;    // a texture (sRGB), tiled; empty: the procedural checker
    double tile_m = 2.0;  // metres per texture repeat
    // The checker's two tones (linear RGB).
    Eigen::Vector3f color_a = render::RenderSettings().floor_color_a;
    Eigen::Vector3f color_b = render::RenderSettings().floor_color_b;
};

// The look's presets (--look): each sets defaults for the sky, the floor, the limbs' tints,
// trails and contacts; a value given explicitly, by a flag or in the scene file, wins
// (spec/look_preset.h).
//  kClean: the day sky over the grey checker, limbs tinted left and right (the defaults);
//  kStudio: the studio sky over a low-contrast grey floor;
//  kReport: a white background, a neutral floor, full-strength tints, trails and contacts on.
enum class LookPreset { kClean, kStudio, kReport };

// Trails: the path of some bones over the last `seconds` of each solid actor's source time,
// drawn as tubes fading with age (scene/trails.h).
struct TrailSpec {
    // Bone names as the skeleton has them, or the parts root, hands, feet, head, left-hand,
    // right-hand, left-foot, right-foot (anim/body_parts.h finds them by name).
    std::vector<std::string> bones;
    double seconds = 1.0;
};

// Bounds of a trail: the window in source seconds, and how many bones it names.
inline constexpr double kMaxTrailSeconds = 60.0;
inline constexpr std::size_t kMaxTrailBones = 32;

// Render-wide look: the preset, trails and foot contacts.
struct FigureSpec {
    LookPreset preset = LookPreset::kClean;
    std::optional<TrailSpec> trail;  // nullopt: no trails
    bool contacts = false;           // mark foot contacts on the floor (scene/trails.h)
};

// The first actor's unwarped motion drawn translucent over it (or beside it, with an offset).
struct GhostSpec {
    bool enabled = false;
    math::Vec3 offset_m = math::Vec3::Zero();
    float opacity = 0.35f;
};

struct RenderSpec {
    std::vector<ActorSpec> actors = std::vector<ActorSpec>(1);  // never empty; the first is the
                                                                // one flags set and rigs follow
    OutputSpec output;
    scene::CameraRig camera;
    SkySpec sky;
    FloorSpec floor;
    QualitySpec quality;
    video::VideoSettings video;  // width, height and fps are taken from the output
    GhostSpec ghost;
    FigureSpec figure;
    // The scene file(s) the spec was read from (ReadSceneFile), protected from being written
    // over like the other inputs.
    std::vector<std::string> scene_files;
};

// Most actors in one render (each costs a clip in memory and its capsules per frame).
inline constexpr std::size_t kMaxActors = 16;

}  // namespace mocap::spec
