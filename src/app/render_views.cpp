// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/render_views.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "io/image_file.h"

namespace mocap::app {
namespace {

// Image inputs are box-filtered down (by an integer factor, io::ReadLinearImage) to what the
// output can show: a panorama's longer side to 2x the output's longer side, a cubemap face (90
// degrees of view) to 1x, a floor texture to 2x; never below these floors nor above these caps.
// A sky is held as 32-bit floats, twice on the CPU while the GL texture is made: the caps bound
// that to 2 x 128 MiB for a panorama and 2 x 384 MiB for six faces.
constexpr int kMinPanoramaSide = 2048, kMaxPanoramaSide = 4096;
constexpr int kMinFaceSide = 512, kMaxFaceSide = 2048;
constexpr int kMinFloorSide = 1024, kMaxFloorSide = 4096;

int SideFor(const render::RenderSettings& settings, int times, int floor, int cap) {
    return std::clamp(times * std::max(settings.width, settings.height), floor, cap);
}

// Whether `path` exists; an error other than "not there" (EACCES in a closed folder, ELOOP, ...)
// is an input error naming the path, not an absent file.
core::Expected<bool> Exists(const std::string& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot open: {}", ec.message()));
    }
    return std::filesystem::exists(status);
}

// The image sky, when the spec names a file (equirectangular panorama) or a folder of six faces.
core::Expected<void> LoadSkyImages(const std::string& sky, render::RenderSettings* settings) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(sky, ec)) {
        static const char* kFaces[] = {"px", "nx", "py", "ny", "pz", "nz"};
        const int max_side = SideFor(*settings, 1, kMinFaceSide, kMaxFaceSide);
        for (const char* face : kFaces) {
            std::string found;
            for (const char* ext : {".exr", ".hdr", ".png", ".jpg", ".tif"}) {
                const std::string candidate = (fs::path(sky) / (face + std::string(ext))).string();
                MOCAP_ASSIGN_OR_RETURN(const bool exists, Exists(candidate));
                if (exists) {
                    found = candidate;
                    break;
                }
            }
            if (found.empty()) {
                return core::Error(core::ErrorKind::kInput, core::FileLoc{sky, 0, 0},
                                   fmt::format("cubemap folder lacks face {} (expected px, nx, "
                                               "py, ny, pz, nz as .exr/.hdr/.png/.jpg)",
                                               face));
            }
            MOCAP_ASSIGN_OR_RETURN(core::FloatImage image, io::ReadLinearImage(found, max_side));
            const int side =
                settings->sky_faces.empty() ? image.width() : settings->sky_faces[0].width();
            if (image.width() != image.height() || image.width() != side) {
                return core::Error(core::ErrorKind::kInput, core::FileLoc{found, 0, 0},
                                   fmt::format("cubemap face is {}x{} (expected square, {}x{} "
                                               "like the first face)",
                                               image.width(), image.height(), side, side));
            }
            settings->sky_faces.push_back(std::move(image));
        }
        return {};
    }
    MOCAP_ASSIGN_OR_RETURN(const bool exists, Exists(sky));
    if (exists) {
        MOCAP_ASSIGN_OR_RETURN(
            settings->sky_panorama,
            io::ReadLinearImage(sky, SideFor(*settings, 2, kMinPanoramaSide, kMaxPanoramaSide)));
        return {};
    }
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("sky '{}' is not a preset, an image or a folder of cubemap "
                                   "faces (expected day, dusk, studio, white or an existing path)",
                                   sky));
}

}  // namespace

void View::Prepare(int k) {
    stage->Build(k, &frame);
    framing->Place(k, &frame);
}

core::Expected<void> View::Render(int k, core::Image* rgba, core::FloatImage* linear) {
    Prepare(k);
    last_frame = k;
    return linear ? renderer->RenderLinear(frame, linear) : renderer->Render(frame, rgba);
}

core::Expected<core::PixelRect> View::RenderChanged(int k, core::Image* rgba,
                                                    std::optional<int> previous) {
    std::optional<render::FrameFootprint> before;
    if (previous && previous == last_frame) {
        before = renderer->last_footprint();
    } else if (previous) {  // drawn by another view: its scene says where
        Prepare(*previous);
        before = renderer->Footprint(frame);
    }
    Prepare(k);
    last_frame = k;
    return renderer->RenderChanged(frame, rgba, before);
}

core::Expected<View> MakeView(const spec::RenderSpec& options,
                              const render::RenderSettings& settings, scene::Stage& stage) {
    View view;
    view.stage = &stage;
    view.spec = &options;
    MOCAP_ASSIGN_OR_RETURN(view.renderer, render::Renderer::Create(settings));
    view.aspect = static_cast<double>(settings.width) / settings.height;
    view.framing.emplace(scene::Framing::Plan(stage, options.camera, view.aspect));
    // An image sky is lit by its lighting preset.
    view.frame.sky = options.sky.image.empty() ? options.sky.preset : options.sky.lighting;
    // The floor is centred on every actor and ball over the whole render, and reaches well
    // beyond them (120 m across, or more for a giant's stage: its camera stands farther off).
    const scene::Bounds bounds = stage.PlacedBounds(true);
    view.frame.floor_center = bounds.center();
    view.frame.floor.half_size_m = static_cast<float>(
        std::max<double>(scene::Floor().half_size_m, 12.0 * (bounds.max - bounds.min).maxCoeff()));
    return view;
}

// `left` and `right` (equal heights) side by side in `out`.
void JoinSideBySide(const core::Image& left, const core::Image& right, core::Image* out) {
    const int w = left.width() + right.width(), h = left.height();
    if (out->width() != w || out->height() != h) *out = core::Image(w, h);
    for (int y = 0; y < h; ++y) {
        std::uint8_t* row = out->data() + static_cast<std::size_t>(y) * w * 4;
        std::memcpy(row, left.data() + static_cast<std::size_t>(y) * left.width() * 4,
                    static_cast<std::size_t>(left.width()) * 4);
        std::memcpy(row + static_cast<std::size_t>(left.width()) * 4,
                    right.data() + static_cast<std::size_t>(y) * right.width() * 4,
                    static_cast<std::size_t>(right.width()) * 4);
    }
}

namespace {

// A label's text: the actor's name, or its motion file's name; at most kMaxLabelBytes (cut at a
// character's start, marked "...").
std::string LabelText(const std::string& name) {
    constexpr std::size_t kMaxLabelBytes = 64;
    std::string text = name.find('/') == std::string::npos
                           ? name
                           : std::filesystem::path(name).filename().string();
    if (text.size() <= kMaxLabelBytes) return text;
    std::size_t cut = kMaxLabelBytes;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
    return text.substr(0, cut) + "...";
}

// Where a point of the world lands in a view `width` x `height` pixels, or nullopt when it is
// behind the camera or outside the view.
std::optional<Eigen::Vector2d> Project(const Eigen::Matrix4d& to_clip, const math::Vec3& p,
                                       int width, int height) {
    const Eigen::Vector4d c = to_clip * p.homogeneous();
    if (!(c.w() > 0)) return std::nullopt;
    const double x = c.x() / c.w(), y = c.y() / c.w();
    if (!(std::abs(x) <= 1 && std::abs(y) <= 1)) return std::nullopt;
    return Eigen::Vector2d((x + 1) / 2 * width, (1 - y) / 2 * height);
}

}  // namespace

core::Expected<void> DrawActorLabels(const View& view, int x_offset, const io::ImageBackend& labels,
                                     core::Image* image) {
    // Below this the 10-pixel text would cover the actors it names.
    constexpr int kMinImageHeight = 150;
    if (image->height() < kMinImageHeight) return {};
    const int view_width = static_cast<int>(std::lround(image->height() * view.aspect));
    const int size = std::clamp(image->height() / 24, 10, 44);
    const Eigen::Matrix4d to_clip =
        view.frame.camera.Projection(view.aspect, false) * view.frame.camera.View();
    const scene::Stage& stage = *view.stage;
    for (int i = 0; i < stage.size(); ++i) {
        if (stage.actor(i).opacity < 1) continue;  // a ghost: it would print over its actor
        // A third of a metre above the head (the bone found by name), or else the highest joint,
        // as the stage posed them for this frame.
        const std::span<const math::Vec3> joints = stage.BuiltJoints(i);
        const int head = stage.HeadJoint(i);
        const math::Vec3 top =
            head >= 0
                ? joints[head]
                : *std::max_element(joints.begin(), joints.end(),
                                    [](const auto& a, const auto& b) { return a.y() < b.y(); });
        const auto at = Project(to_clip, top + math::Vec3(0, 0.3, 0), view_width, image->height());
        if (!at) continue;  // off screen: no label pinned to an edge
        MOCAP_TRY(labels.draw_label(image, x_offset + static_cast<int>(std::lround(at->x())),
                                    std::max(size, static_cast<int>(std::lround(at->y()))),
                                    LabelText(stage.actor(i).name), size, /*centred=*/true));
    }
    return {};
}

// --burn-in: a caption at the bottom left (clip, output frame and time, source time, warp);
// with --side-by-side each half says which it is.
core::Expected<void> BurnIn(const spec::RenderSpec& options, const scene::Stage& stage,
                            const scene::Stage* original, int k, const io::ImageBackend& labels,
                            core::Image* image) {
    const int size = std::clamp(image->height() / 30, 10, 40);
    const int margin = size / 2;
    const int half = original ? image->width() / 2 : 0;
    if (original) {
        if (auto ok = labels.draw_label(image, margin, margin + size, "original", size, false);
            !ok) {
            return ok;
        }
        if (auto ok = labels.draw_label(image, half + margin, margin + size,
                                        "warped: " + stage.actor(0).warp_description, size, false);
            !ok) {
            return ok;
        }
    }
    if (!options.output.burn_in) return {};
    const std::string clip =
        std::filesystem::path(options.actors.front().MotionFile()).filename().string();
    const std::string text =
        fmt::format("{}   frame {}   {:.3f} s   source {:.3f} s   {}", clip, k, k / stage.fps(),
                    stage.SourceTime(0, k), stage.actor(0).warp_description);
    return labels.draw_label(image, half + margin, image->height() - margin, text, size, false);
}

core::Expected<render::RenderSettings> MakeRenderSettings(const spec::RenderSpec& spec,
                                                          bool linear_float) {
    render::RenderSettings settings;
    settings.width = spec.output.width;
    settings.height = spec.output.height;
    settings.antialiasing = spec.quality.antialiasing;
    settings.shadow_map_size = spec.quality.shadow_map_size;
    settings.shader_dir = spec.quality.shader_dir;
    settings.floor_color_a = spec.floor.color_a;
    settings.floor_color_b = spec.floor.color_b;
    // OpenEXR keeps linear light: render into half floats and write them as they are.
    settings.linear_float = linear_float;
    if (!spec.sky.image.empty()) MOCAP_TRY(LoadSkyImages(spec.sky.image, &settings));
    if (!spec.floor.image.empty()) {
        MOCAP_ASSIGN_OR_RETURN(
            settings.floor_texture,
            io::ReadImage(spec.floor.image, SideFor(settings, 2, kMinFloorSide, kMaxFloorSide)));
        settings.floor_tile_m = static_cast<float>(spec.floor.tile_m);
    }
    return settings;
}

}  // namespace mocap::app
