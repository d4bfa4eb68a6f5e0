// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Renderer: draws a scene::FrameScene with OpenGL 4.5 core into an offscreen framebuffer and
// reads it back into a core::Image (RGBA8, sRGB, rows top-down). Passes, per frame:
//  1. shadow: the casters' depth from the sun into a shadow map fitted to their bounds;
//  2. main, into an sRGB framebuffer (multisampled only with the kMsaa modes): the cached
//     background (the analytic sky and the filtered procedural floor), the floor again where a
//     caster can shadow it, then the instanced capsules (bones, joints, ball), ray-traced on
//     a coarse mesh's fragments; with analytic antialiasing, the fully covered pixels first,
//     then the partly covered ones blended by their coverage;
//  3. resolve (multisampling only), then readback through a pixel buffer object. The projection
//     is flipped in y, so GL's bottom-up rows arrive top-down with no CPU flip.
// Lighting is linear; the sRGB framebuffer encodes on write. Requires a current Context; owns
// its GL objects; reuses every buffer across frames (no per-frame allocation at steady state).
#pragma once

#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/image.h"
#include "gl/objects.h"
#include "render/shader_library.h"
#include "scene/frame_scene.h"

namespace mocap::render {

// How the actors' edges are antialiased (the floor and sky filter themselves).
//  kAnalytic: each pixel's exact coverage of each capsule, from its eye ray (see actor.frag);
//    smooth round silhouettes at no multisampling cost. The default.
//  kMsaa2/4/8: hardware multisampling of a finer mesh.
//  kNone: the exact capsule, one sample per pixel.
enum class Antialiasing { kAnalytic, kMsaa2, kMsaa4, kMsaa8, kNone };
// "analytic", "msaa2", "msaa4", "msaa8", "none"; nullopt for anything else.
std::optional<Antialiasing> ParseAntialiasing(std::string_view name);
// Samples per pixel of the framebuffer: 1 except for the kMsaa modes.
int SampleCount(Antialiasing aa);

struct RenderSettings {
    int width = 1280;
    int height = 720;
    Antialiasing antialiasing = Antialiasing::kAnalytic;
    int shadow_map_size = 512;  // texels per side; the map covers only the casters
    std::string shader_dir;     // see ShaderLibrary
    // Render into linear half-float targets and read back floats (RenderLinear) instead of
    // sRGB bytes (Render): for OpenEXR output, which keeps the light values unquantised.
    bool linear_float = false;
    // Image sky (instead of the analytic preset's gradient; its sun and ambient still light the
    // scene): an equirectangular panorama, or six cubemap faces in GL order +x -x +y -y +z -z
    // (square, equal size). Linear light, rows top-down.
    std::optional<core::FloatImage> sky_panorama;
    std::vector<core::FloatImage> sky_faces;
    // Floor texture (sRGB, rows top-down), repeated every floor_tile_m metres; else the checker.
    std::optional<core::Image> floor_texture;
    float floor_tile_m = 2.0f;
};

class Renderer {
  public:
    // Builds programs, meshes and framebuffers. Fails (kGl) on a shader or framebuffer error,
    // (kUsage) on a size outside 16..8192.
    static core::Expected<std::unique_ptr<Renderer>> Create(const RenderSettings& settings);

    // Draws `scene` and reads the frame into `image` (resized to the settings' size). Render
    // needs linear_float off; RenderLinear needs it on.
    core::Expected<void> Render(const scene::FrameScene& scene, core::Image* image);
    core::Expected<void> RenderLinear(const scene::FrameScene& scene, core::FloatImage* image);

    const RenderSettings& settings() const { return settings_; }

    ~Renderer();

  private:
    struct State;
    explicit Renderer(RenderSettings settings);
    // The three passes and the resolve; leaves the frame in the resolved framebuffer.
    core::Expected<void> Draw(const scene::FrameScene& scene);
    // Reads the resolved frame through the pixel buffer object into `out` (`bytes` bytes).
    core::Expected<void> ReadBack(GLenum type, std::size_t bytes, void* out);
    RenderSettings settings_;
    std::unique_ptr<State> state_;
};

}  // namespace mocap::render
