// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// What `render` draws with: the renderer's settings from a spec (images read), one View per
// viewport (a stage, its renderer and its camera's box), and the 8-bit finishing touches
// (side-by-side joins, burn-in captions).
#pragma once

#include <memory>
#include <optional>

#include "core/image.h"
#include "io/image_backend.h"
#include "render/renderer.h"
#include "scene/framing.h"
#include "scene/stage.h"
#include "spec/render_spec.h"

namespace mocap::app {

// The renderer's settings for `spec`, with its sky and floor images read. `linear_float`: the
// sink wants linear light (OpenEXR).
core::Expected<render::RenderSettings> MakeRenderSettings(const spec::RenderSpec& spec,
                                                          bool linear_float);

// One viewport: a stage, its renderer and its cameras. Borrows the stage and the spec.
struct View {
    scene::Stage* stage = nullptr;
    const spec::RenderSpec* spec = nullptr;
    std::unique_ptr<render::Renderer> renderer;
    std::optional<scene::Framing> framing;  // set by MakeView
    scene::FrameScene frame;
    double aspect = 1;              // this view's width / height
    core::Image image;              // this view's pixels, when it is one of several
    std::optional<int> last_frame;  // the output frame this view's renderer drew last

    // Output frame k into `rgba` (8-bit sinks) or `linear` (when not null).
    core::Expected<void> Render(int k, core::Image* rgba, core::FloatImage* linear);
    // Of output frame k, only the rectangle where it can differ from output frame `previous`
    // (none: everywhere), which this view or another (on another thread) rendered just before:
    // returns it, and `rgba` becomes its pixels (render::Renderer::RenderChanged).
    core::Expected<core::PixelRect> RenderChanged(int k, core::Image* rgba,
                                                  std::optional<int> previous);
    // Builds frame k's scene and camera into `frame` (Render and RenderChanged start so).
    void Prepare(int k);
};

// A view of `stage` with its own renderer (its background cache and dirty rectangles are its
// own) on the current GL context.
core::Expected<View> MakeView(const spec::RenderSpec& spec, const render::RenderSettings& settings,
                              scene::Stage& stage);

// `left` and `right` (equal heights) side by side in `out`.
void JoinSideBySide(const core::Image& left, const core::Image& right, core::Image* out);

// --labels: each actor of `view` named above its head, as the view rendered its last frame, in
// `image` (the view's pixels start `x_offset` pixels from its left).
core::Expected<void> DrawActorLabels(const View& view, int x_offset, const io::ImageBackend& labels,
                                     core::Image* image);

// --burn-in: a caption at the bottom left (clip, output frame and time, source time, warp);
// with --side-by-side (`original` set) each half says which it is.
core::Expected<void> BurnIn(const spec::RenderSpec& spec, const scene::Stage& stage,
                            const scene::Stage* original, int k, const io::ImageBackend& labels,
                            core::Image* image);

}  // namespace mocap::app
