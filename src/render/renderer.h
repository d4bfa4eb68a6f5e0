// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Renderer: draws a scene::FrameScene with OpenGL 4.5 core into an offscreen framebuffer and
// reads it back into a core::Image (RGBA8, sRGB, rows top-down). Passes, per frame:
//  1. shadow: the casters' depth from the sun into a shadow map fitted to their bounds;
//  2. main, into a multisampled sRGB framebuffer: instanced capsules (bones, joints, ball), the
//     floor (filtered procedural checker, shadowed where a caster can shadow it), then the
//     analytic sky behind everything (depth test LEQUAL at the far plane);
//  3. resolve, then readback through a pixel buffer object. The projection is flipped in y, so
//     GL's bottom-up rows arrive top-down with no CPU flip.
// Lighting is linear; the sRGB framebuffer encodes on write. Requires a current Context; owns
// its GL objects; reuses every buffer across frames (no per-frame allocation at steady state).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/image.h"
#include "gl/objects.h"
#include "render/shader_library.h"
#include "scene/frame_scene.h"

namespace mocap::render {

struct RenderSettings {
    int width = 1280;
    int height = 720;
    int msaa_samples = 4;        // 1 = no antialiasing
    int shadow_map_size = 1024;  // texels per side; the map covers only the casters
    std::string shader_dir;      // see ShaderLibrary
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
    // (kUsage) on a size outside 16..8192 or unsupported sample count.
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
