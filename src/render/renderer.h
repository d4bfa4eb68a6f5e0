// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Renderer: draws a scene::FrameScene with OpenGL 4.5 core into an offscreen framebuffer and
// reads it back into a core::Image (RGBA8, sRGB, rows top-down). Capsules are round cones
// (capsule.glsl), ray-traced on a coarse mesh's fragments. Passes, per frame:
//  1. shadow (DrawShadowPass): the casters' depth from the sun (a finer mesh's own) into a
//     shadow map fitted to their bounds, for the bodies' self-shadows;
//  1b. floor light (DrawFloorLight): each solid capsule's closed-form occlusion of the sun and
//     the sky on the floor it reaches, multiplied into a floor light map (floor_light.frag);
//  2. main, into an sRGB framebuffer (multisampled only with the kMsaa modes): the cached
//     background (UpdateBackground: the analytic sky and the filtered procedural floor), the
//     floor again where casters reach it, lit by the floor light map (DrawShadowedFloor), then
//     the solid capsules (DrawSolidActors): with analytic antialiasing, each fully covered
//     pixel's winner by the true surfaces' depth (a winner pass into the main depth, marking
//     the stencil), each shaded once as its winner (actor_deferred.frag), then the partly
//     covered pixels blended by their coverage, tested against those depths; ghosts, trails and
//     contact marks last (DrawGhosts), one translucent layer;
//  3. resolve (Resolve, multisampling only), then readback (of the whole frame, or with
//     RenderChanged only of what changed). The projection is flipped in y, so GL's bottom-up
//     rows arrive top-down with no CPU flip.
// Lighting is linear; the sRGB framebuffer encodes on write. Requires a current Context; owns
// its GL objects; reuses every buffer across frames (no per-frame allocation at steady state).
// On llvmpipe only a depth or stencil test before the shader saves work (a discard or a branch
// does not), which is what the pass structure is built around.
#pragma once

#include <memory>
#include <optional>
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
// Samples per pixel of the framebuffer: 1 except for the kMsaa modes.
int SampleCount(Antialiasing aa);

// The bounds RenderSettings::Validate() enforces, inclusive: the image's width and height in
// pixels, and the shadow map's side in texels.
inline constexpr int kMinImageSize = 16, kMaxImageSize = 8192;
inline constexpr int kMinShadowMap = 64, kMaxShadowMap = 8192;

// What a Renderer is built for, fixed for its lifetime (Renderer::Create copies it).
struct RenderSettings {
    int width = 1280;  // pixels, kMinImageSize..kMaxImageSize
    int height = 720;  // pixels, kMinImageSize..kMaxImageSize
    Antialiasing antialiasing = Antialiasing::kAnalytic;
    // Texels per side, kMinShadowMap..kMaxShadowMap; the map covers only the casters.
    int shadow_map_size = 512;
    std::string shader_dir;  // see ShaderLibrary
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
    float floor_tile_m = 2.0f;  // metres per texture repeat, finite and > 0
    // Finish each pass and count its cost (Renderer::pass_costs): for measurement alone
    // (bench/render_benchmark's `passes`), since it stalls the pipeline at every pass.
    bool profile_passes = false;
    // The procedural floor's two checker colours (1 m squares): linear RGB, each channel in
    // [0, 1]. Unused with a floor texture.
    Eigen::Vector3f floor_color_a{0.50f, 0.50f, 0.49f};
    Eigen::Vector3f floor_color_b{0.38f, 0.38f, 0.37f};

    // Fails (kUsage) on the first setting out of range, in this struct's own terms:
    //  - width or height outside kMinImageSize..kMaxImageSize;
    //  - shadow_map_size outside kMinShadowMap..kMaxShadowMap;
    //  - floor_tile_m not finite, or not > 0;
    //  - a channel of floor_color_a or floor_color_b not finite, or outside [0, 1].
    // The images (sky_panorama, sky_faces, floor_texture) are checked by Renderer::Create.
    core::Expected<void> Validate() const;
};

// What one pass of the frames drawn so far cost (RenderSettings::profile_passes).
struct PassCost {
    std::string name;  // the pass, as Renderer::Draw's steps name it ("shadow", "edges")
    double cpu_s = 0;  // this thread's CPU seconds in it, each frame finished after it
    // Fragment shader invocations (GL_FRAGMENT_SHADER_INVOCATIONS; llvmpipe counts every pixel
    // of each 4x4 block a triangle touches, tested before the shader or not); 0 without the
    // query.
    double fragments = 0;
};

// Everything the background (sky and unshadowed floor) depends on besides the renderer's
// settings (the floor's colours, tile and texture are settings).
struct BackgroundKey {
    math::Vec3 eye, target, up;
    double fov_y_deg, near_m, far_m;
    scene::SkyPreset sky;
    math::Vec3 floor_center;
    float floor_half_size;
    bool operator==(const BackgroundKey&) const = default;
};

// What a frame leaves on its image besides the background: the background it is drawn over, and
// the pixels it draws over it (its capsules, their shadows and their occlusion of the floor).
// Two frames over the same background differ only inside the union of their drawn rectangles.
struct FrameFootprint {
    BackgroundKey background;
    core::PixelRect drawn;  // empty: the frame is the background
};

class Renderer {
  public:
    // Builds programs, meshes, framebuffers and textures. Fails (kUsage) where
    // settings.Validate() does, (kInput) on cubemap faces that are not square and of one size,
    // (kGl) on a shader or framebuffer error.
    static core::Expected<std::unique_ptr<Renderer>> Create(const RenderSettings& settings);

    // Draws `scene` and reads the frame into `image` (resized to the settings' size). Render
    // needs linear_float off; RenderLinear needs it on.
    core::Expected<void> Render(const scene::FrameScene& scene, core::Image* image);
    core::Expected<void> RenderLinear(const scene::FrameScene& scene, core::FloatImage* image);
    // Render, but reads back only the pixels that can differ from the frame whose footprint is
    // `previous` (all of them without one, or when its background is another), and returns that
    // rectangle: `image` becomes its size and holds those pixels alone. For a consumer that
    // keeps the previous frame (the video sink), whichever renderer drew it; the rest of the
    // frame equals it.
    core::Expected<core::PixelRect> RenderChanged(const scene::FrameScene& scene,
                                                  core::Image* image,
                                                  const std::optional<FrameFootprint>& previous);
    // `scene`'s footprint as drawn with these settings (nothing is drawn).
    FrameFootprint Footprint(const scene::FrameScene& scene) const;
    // The footprint of the frame this renderer drew last (none before the first).
    const std::optional<FrameFootprint>& last_footprint() const { return last_footprint_; }

    const RenderSettings& settings() const { return settings_; }
    // CPU seconds this thread spent reading frames back so far (the drawing is finished
    // before, so this is the copy alone).
    double readback_cpu_seconds() const { return readback_cpu_s_; }
    // With settings().profile_passes, each pass's cost over the frames drawn (in pass order;
    // empty otherwise), and the number of those frames.
    const std::vector<PassCost>& pass_costs() const { return pass_costs_; }
    int profiled_frames() const { return profiled_frames_; }
    // Forgets the costs so far (a benchmark's warm-up frame, with its shader compilation).
    void ClearPassCosts() {
        pass_costs_.clear();
        profiled_frames_ = 0;
    }

    ~Renderer();

  private:
    struct State;  // the GL objects, and what persists between frames (renderer.cpp)
    struct Frame;  // one frame's plan: light, camera, floor quads, pixel rectangles (renderer.cpp)
    explicit Renderer(RenderSettings settings);

    // Create's steps, in order; each fills its part of state_.
    core::Expected<void> BuildPrograms();
    void CreateCapsuleMeshes();
    void CreateMainTargets();
    void CreateBackgroundTarget();
    void CreateShadowMap();
    void CreateFloorLightMap();
    core::Expected<void> CheckFramebuffers() const;
    void UploadSkyPanorama();
    core::Expected<void> UploadSkyCube();
    void UploadFloorTexture();

    // The passes above and the resolve; leaves the frame in the resolved framebuffer and its
    // footprint in last_footprint_.
    core::Expected<void> Draw(const scene::FrameScene& scene);
    // Draw's steps, in order.
    core::Expected<void> StageCapsules(const scene::FrameScene& scene);
    void ReserveInstances(std::size_t count);
    Frame PlanFrame(const scene::FrameScene& scene) const;
    void DrawShadowPass(const Frame& frame);
    void DrawFloorLight(const Frame& frame);
    void SetFrameUniforms(const Frame& frame, const scene::FrameScene& scene);
    // What UpdateBackground did to the cached background, for BeginMainPass.
    enum class BackgroundUpdate {
        kKept,     // it is this frame's already: only the dirty rectangle is copied
        kRedrawn,  // drawn again (sky and floor, or the floor over the sky it kept when the
                   // camera stopped): all of it is copied
        kSkyOnly,  // it holds the sky alone (the camera moved, without turning): all of it is
                   // copied, and the floor drawn over it
    };
    BackgroundUpdate UpdateBackground(const Frame& frame, const scene::FrameScene& scene);
    void DrawFloor(const Frame& frame);
    void DrawSky(const Frame& frame);
    void BeginMainPass(BackgroundUpdate background, Frame* frame);
    void DrawShadowedFloor(const Frame& frame);
    void DrawActors(const Frame& frame, const scene::FrameScene& scene);
    void DrawSolidActors(const Frame& frame, bool analytic);
    void DrawGhosts(const Frame& frame);
    void Resolve(const Frame& frame);
    // With profile_passes: finishes the GL work so far and books it to the pass `name` (the
    // first call of a frame, with null, starts the count).
    void EndPass(const char* name);
    // Reads `rect` of the resolved frame into `out` as RGBA bytes (type GL_UNSIGNED_BYTE) or
    // floats (GL_FLOAT), rows top-down and `row_pixels` apart, its top-left pixel first.
    core::Expected<void> ReadBack(const core::PixelRect& rect, GLenum type, void* out,
                                  int row_pixels);

    RenderSettings settings_;
    std::unique_ptr<State> state_;
    std::optional<FrameFootprint> last_footprint_;
    double readback_cpu_s_ = 0;
    std::vector<PassCost> pass_costs_;
    int profiled_frames_ = 0;
    double pass_start_cpu_s_ = 0;
};

}  // namespace mocap::render
