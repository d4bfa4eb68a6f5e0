// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "render/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "core/cpu_time.h"

namespace mocap::render {
namespace {

using Eigen::Matrix4f;
using Eigen::Vector3f;

// Largest number of capsules per frame (bones, joints, balls of all actors): their indices and
// kNoWinner fit the winner target's 16 bits.
constexpr int kMaxCapsules = 65535;
// The winner target's value where no capsule covers the pixel.
constexpr std::uint16_t kNoWinner = 0xFFFF;

// How far behind the nearest caster (along the sun's rays, metres) a point must be to count as
// shadowed; with the normal offset in common.glsl it keeps lit surfaces free of acne.
constexpr float kShadowBiasM = 0.005f;

struct Instance {
    float start[4];        // xyz, radius there (metres)
    float end[4];          // xyz, radius there (metres)
    float color[4];        // rgb, specular
    float start_color[4];  // rgb, blend length (metres; see scene::Capsule)
    float extra[4];        // opacity, this instance's index, unused, unused
};
// actor_deferred.frag reads each instance as this many RGBA32F texels (instance_texels).
constexpr int kTexelsPerInstance = 5;
static_assert(sizeof(Instance) == kTexelsPerInstance * 4 * sizeof(float));

struct SkyLook {
    Vector3f sun_dir;
    Vector3f sun_color;
    Vector3f zenith, horizon, ground;
    Vector3f sun_disc;
    Vector3f ambient_sky, ambient_ground;
};

// Colours are linear. The floor fades into `horizon` at a distance.
SkyLook LookOf(scene::SkyPreset sky) {
    switch (sky) {
        case scene::SkyPreset::kDusk:
            return {Vector3f(-0.62f, 0.30f, -0.72f).normalized(),
                    {1.45f, 0.82f, 0.48f},
                    {0.10f, 0.12f, 0.30f},
                    {0.95f, 0.45f, 0.22f},
                    {0.16f, 0.10f, 0.09f},
                    {1.0f, 0.55f, 0.25f},
                    {0.26f, 0.22f, 0.32f},
                    {0.16f, 0.10f, 0.08f}};
        case scene::SkyPreset::kStudio:
            return {Vector3f(0.35f, 0.85f, 0.40f).normalized(),
                    {1.05f, 1.03f, 1.0f},
                    {0.30f, 0.31f, 0.33f},
                    {0.58f, 0.58f, 0.58f},
                    {0.50f, 0.50f, 0.50f},
                    {0.0f, 0.0f, 0.0f},
                    {0.42f, 0.42f, 0.44f},
                    {0.22f, 0.22f, 0.22f}};
        case scene::SkyPreset::kWhite:  // a white page: the studio's light, no visible sky
            return {Vector3f(0.35f, 0.85f, 0.40f).normalized(),
                    {0.95f, 0.94f, 0.92f},
                    {1.0f, 1.0f, 1.0f},
                    {1.0f, 1.0f, 1.0f},
                    {1.0f, 1.0f, 1.0f},
                    {0.0f, 0.0f, 0.0f},
                    {0.50f, 0.50f, 0.52f},
                    {0.26f, 0.26f, 0.26f}};
        case scene::SkyPreset::kDay:
        default:
            return {Vector3f(0.45f, 0.78f, 0.42f).normalized(),
                    {1.35f, 1.27f, 1.15f},
                    {0.10f, 0.25f, 0.62f},
                    {0.58f, 0.70f, 0.86f},
                    {0.32f, 0.31f, 0.29f},
                    {1.0f, 0.95f, 0.85f},
                    {0.30f, 0.38f, 0.52f},
                    {0.20f, 0.18f, 0.16f}};
    }
}

// The camera's view and projection for a `w` x `h` image, flipped in y (rows read back
// top-down).
Matrix4f ViewProjection(const scene::Camera& camera, int w, int h) {
    const double aspect = static_cast<double>(w) / h;
    const Matrix4f view = camera.View().cast<float>();
    const Matrix4f proj = camera.Projection(aspect, /*flip_y=*/true).cast<float>();
    return proj * view;
}

// The unit direction the camera looks in (world axes).
Vector3f ViewForward(const scene::Camera& camera) {
    return (camera.target - camera.eye).normalized().cast<float>();
}

// Clip space to view directions in world axes, for a `w` x `h` image: the inverse of the
// projection times the view's rotation alone (the eye at the origin).
Eigen::Matrix4d RotationInverseViewProjection(const scene::Camera& camera, int w, int h) {
    Eigen::Matrix4d view = camera.View();
    view.block<3, 1>(0, 3).setZero();
    const Eigen::Matrix4d proj = camera.Projection(static_cast<double>(w) / h, /*flip_y=*/true);
    return (proj * view).inverse();
}

// Window positions (x, y, 1; pixels) to the directions of their eye rays (world axes, not unit),
// through the far plane (capsule.glsl's PixelRay).
Eigen::Matrix3f PixelRayMatrix(const scene::Camera& camera, int w, int h) {
    Eigen::Matrix<double, 4, 3> window_to_clip = Eigen::Matrix<double, 4, 3>::Zero();
    window_to_clip(0, 0) = 2.0 / w;
    window_to_clip(0, 2) = -1.0;
    window_to_clip(1, 1) = 2.0 / h;
    window_to_clip(1, 2) = -1.0;
    window_to_clip(2, 2) = 1.0;  // the far plane
    window_to_clip(3, 2) = 1.0;
    const Eigen::Matrix<double, 4, 3> rays =
        RotationInverseViewProjection(camera, w, h) * window_to_clip;
    return rays.topRows<3>().cast<float>();
}

// The same for the sky, rounded: RotationInverseViewProjection. The sky is drawn with it,
// so its pixels depend on where the camera looks and not where it stands. Each entry keeps 16
// significant bits (a direction within 1e-5, a hundredth of a pixel): a camera that only moves
// computes its rotation from a difference of positions, whose last bits change as it goes, and
// at 24 bits that changed a float of the matrix every few steps. (The last row, w = 1 / far,
// does not survive the rounding beyond a far plane of 4 km; sky.frag does not use it.)
Matrix4f SkyInverseViewProjection(const scene::Camera& camera, int w, int h) {
    return RotationInverseViewProjection(camera, w, h)
        .unaryExpr([](double x) {
            int exponent = 0;
            const double mantissa = std::frexp(x, &exponent);  // in [0.5, 1), or 0
            return std::ldexp(std::round(mantissa * 65536.0) / 65536.0, exponent);
        })
        .cast<float>();
}

// Everything the sky's pixels depend on besides the renderer's settings, compared bit for bit:
// two frames with equal keys have the same sky, pixel for pixel.
struct SkyKey {
    Matrix4f inverse_view_projection;  // SkyInverseViewProjection
    scene::SkyPreset sky;
    bool operator==(const SkyKey& o) const {
        return sky == o.sky &&
               std::memcmp(inverse_view_projection.data(), o.inverse_view_projection.data(),
                           sizeof(float) * 16) == 0;
    }
};

BackgroundKey BackgroundKeyOf(const scene::FrameScene& scene) {
    return {scene.camera.eye,       scene.camera.target, scene.camera.up, scene.camera.fov_y_deg,
            scene.camera.near_m,    scene.camera.far_m,  scene.sky,       scene.floor_center,
            scene.floor.half_size_m};
}

// Pixel rectangles in GL window coordinates, which are the image's: the projection is flipped
// in y, so GL row y is the image's row y.
using core::PixelRect;

// The end radius the shaders get: within half the capsule's length of its start radius (see
// ConeLean in capsule.glsl; a cone leaning further is nearly one of its end spheres anyway).
float ShaderEndRadius(const scene::Capsule& c) {
    const float half_length = 0.5f * (c.end - c.start).norm();
    return std::clamp(c.EndRadius(), c.radius - half_length, c.radius + half_length);
}

// The pixels a world box can cover, with a margin for antialiasing; the whole frame when part
// of the box is behind the eye.
PixelRect ProjectBox(const Eigen::AlignedBox3f& box, const Matrix4f& view_proj, int w, int h) {
    float x_lo = 1e30f, y_lo = 1e30f, x_hi = -1e30f, y_hi = -1e30f;
    for (int i = 0; i < 8; ++i) {
        const Vector3f corner = box.corner(static_cast<Eigen::AlignedBox3f::CornerType>(i));
        const Eigen::Vector4f clip = view_proj * corner.homogeneous();
        if (clip.w() <= 1e-4f) return {0, 0, w, h};
        const float x = (clip.x() / clip.w() * 0.5f + 0.5f) * w;
        const float y = (clip.y() / clip.w() * 0.5f + 0.5f) * h;
        x_lo = std::min(x_lo, x);
        x_hi = std::max(x_hi, x);
        y_lo = std::min(y_lo, y);
        y_hi = std::max(y_hi, y);
    }
    constexpr int kMargin = 2;
    PixelRect r{
        static_cast<int>(std::floor(x_lo)) - kMargin, static_cast<int>(std::floor(y_lo)) - kMargin,
        static_cast<int>(std::ceil(x_hi)) + kMargin, static_cast<int>(std::ceil(y_hi)) + kMargin};
    r.x0 = std::clamp(r.x0, 0, w);
    r.x1 = std::clamp(r.x1, 0, w);
    r.y0 = std::clamp(r.y0, 0, h);
    r.y1 = std::clamp(r.y1, 0, h);
    return r;
}

struct MeshVertex {
    float unit[3];
    float end;
};

// Instances [first, first + count) of the instance buffer.
struct InstanceRun {
    GLsizei first = 0;
    GLsizei count = 0;
};

// One tessellation of the capsule mesh inside the shared vertex and index buffers.
struct CapsuleMesh {
    GLsizei index_count = 0;
    std::uintptr_t first_index_bytes = 0;  // offset into the index buffer
    // How far its vertices are pushed out (x radius) so that its triangles contain the exact
    // capsule: 1 / the smallest distance from the centre to a face plane of the unit mesh.
    float inflate = 1.0f;
};

// Appends a unit sphere of `slices` x (2 * `half_stacks`) quads, split at z = 0, to the
// buffers. Coarse tessellations serve the ray-traced passes (the mesh only has to contain the
// capsule); the fine one is for multisampling, where the mesh's own edges are the silhouette.
CapsuleMesh AppendCapsuleMesh(int slices, int half_stacks, std::vector<MeshVertex>* vertices,
                              std::vector<std::uint16_t>* indices) {
    CapsuleMesh mesh;
    mesh.first_index_bytes = indices->size() * sizeof(std::uint16_t);
    const std::size_t first_vertex = vertices->size();
    std::vector<std::pair<double, float>> rings;  // polar angle from -z, end
    for (int i = 0; i <= half_stacks; ++i) rings.push_back({math::kPi / 2 * i / half_stacks, 0.f});
    for (int i = 0; i <= half_stacks; ++i) {
        rings.push_back({math::kPi / 2 + math::kPi / 2 * i / half_stacks, 1.f});
    }
    for (const auto& [theta, end] : rings) {
        for (int s = 0; s <= slices; ++s) {
            const double phi = 2 * math::kPi * s / slices;
            const double r = std::sin(theta);
            vertices->push_back(
                {{static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                  static_cast<float>(-std::cos(theta))},
                 end});
        }
    }
    const std::size_t row = slices + 1;
    auto unit = [&](std::size_t i) {
        const MeshVertex& v = (*vertices)[i];
        return Eigen::Vector3d(v.unit[0], v.unit[1], v.unit[2]);
    };
    // The mesh is convex, so it contains the capsule when every face plane is at least the
    // radius from the axis. The body's faces (the z = 0 seam, stretched) are cos(pi / slices)
    // from it, farther than the caps' nearest.
    double nearest_face = 1.0;
    for (std::size_t ring = 0; ring + 1 < rings.size(); ++ring) {
        for (int s = 0; s < slices; ++s) {
            const std::size_t a = first_vertex + ring * row + s, b = a + 1, c = a + row, d = c + 1;
            // Counter-clockwise seen from outside: a -> b turns around +z, a -> c goes up.
            for (const std::size_t i : {a, b, c, b, d, c}) {
                indices->push_back(static_cast<std::uint16_t>(i));
            }
            for (const auto& [i, j, k] : {std::array{a, b, c}, std::array{b, d, c}}) {
                const Eigen::Vector3d p = unit(i), q = unit(j), r = unit(k);
                const Eigen::Vector3d normal = (q - p).cross(r - p);
                if (normal.norm() < 1e-9) continue;  // degenerate at a pole, or the z = 0 seam
                nearest_face = std::min(nearest_face, std::abs(normal.normalized().dot(p)));
            }
        }
    }
    CHECK(vertices->size() <= 65536);
    mesh.index_count = static_cast<GLsizei>(indices->size() - mesh.first_index_bytes / 2);
    mesh.inflate = static_cast<float>(1.0 / nearest_face);
    return mesh;
}

// Samples on each end's half of the edge ring (actor.vert, EDGE_RING): the cap's half turn in
// kRingCapSteps steps.
constexpr int kRingCapSteps = 10;
// Steps along each side of the edge ring (kRingSideSteps - 1 samples between the caps).
constexpr int kRingSideSteps = 4;
// Capsules the ring draws: both ends within 25 degrees of the view's axis (cos), and a tapered one
// at least 30 degrees from end-on (sin); the others keep the mesh's edges (StageCapsules).
constexpr float kRingMaxOffAxisCos = 0.906f;
constexpr float kRingMinSinFromEndOn = 0.5f;

// Appends the edge ring: around the outline, the start's cap from -90 to +90 degrees, the side
// from there to the end, the end's cap, and the other side back (unit = cos, sin, 0 inner or 1
// outer; end = where along the axis the sample's search starts: 0 the start, 1 the end, between
// them a side sample, searched straight across), joined into a closed band of triangles.
CapsuleMesh AppendEdgeRing(std::vector<MeshVertex>* vertices, std::vector<std::uint16_t>* indices) {
    CapsuleMesh mesh;
    mesh.first_index_bytes = indices->size() * sizeof(std::uint16_t);
    const std::size_t first = vertices->size();
    auto sample = [&](float cos_phi, float sin_phi, float end) {
        for (const float side : {0.f, 1.f}) vertices->push_back({{cos_phi, sin_phi, side}, end});
    };
    auto cap = [&](float end) {
        for (int i = 0; i <= kRingCapSteps; ++i) {
            const double phi = math::kPi * (static_cast<double>(i) / kRingCapSteps - 0.5);
            sample(static_cast<float>(std::cos(phi)), static_cast<float>(std::sin(phi)), end);
        }
    };
    auto side = [&](float across, bool from_start) {
        for (int i = 1; i < kRingSideSteps; ++i) {
            const int k = from_start ? i : kRingSideSteps - i;
            sample(0.f, across, static_cast<float>(k) / kRingSideSteps);
        }
    };
    cap(0.f);
    side(1.f, true);
    cap(1.f);
    side(-1.f, false);
    const std::size_t samples = (vertices->size() - first) / 2;
    for (std::size_t k = 0; k < samples; ++k) {
        const std::size_t in = first + 2 * k, out = in + 1;
        const std::size_t next_in = first + 2 * ((k + 1) % samples), next_out = next_in + 1;
        for (const std::size_t i : {in, out, next_in, next_in, out, next_out}) {
            indices->push_back(static_cast<std::uint16_t>(i));
        }
    }
    CHECK(vertices->size() <= 65536);
    mesh.index_count = static_cast<GLsizei>(indices->size() - mesh.first_index_bytes / 2);
    return mesh;
}

Matrix4f LookAt(const Vector3f& eye, const Vector3f& target, const Vector3f& up) {
    const Vector3f f = (target - eye).normalized();
    const Vector3f s = f.cross(up).normalized();
    const Vector3f u = s.cross(f);
    Matrix4f m = Matrix4f::Identity();
    m.row(0) << s.x(), s.y(), s.z(), -s.dot(eye);
    m.row(1) << u.x(), u.y(), u.z(), -u.dot(eye);
    m.row(2) << -f.x(), -f.y(), -f.z(), f.dot(eye);
    return m;
}

Matrix4f Ortho(float l, float r, float b, float t, float n, float f) {
    Matrix4f m = Matrix4f::Identity();
    m(0, 0) = 2 / (r - l);
    m(1, 1) = 2 / (t - b);
    m(2, 2) = -2 / (f - n);
    m(0, 3) = -(r + l) / (r - l);
    m(1, 3) = -(t + b) / (t - b);
    m(2, 3) = -(f + n) / (f - n);
    return m;
}

// A floor quad (x, z corners in metres, in triangle-strip order: x-, x+ at one end, then the
// other).
using FloorQuad = std::array<Eigen::Vector2f, 4>;

FloorQuad CornersOf(const Eigen::AlignedBox2f& box) {
    FloorQuad quad;
    for (int i = 0; i < 4; ++i) {
        quad[i] = Eigen::Vector2f(i & 1 ? box.max().x() : box.min().x(),
                                  i & 2 ? box.max().y() : box.min().y());
    }
    return quad;
}

// How far the light box reaches beyond the casters on every side, metres.
constexpr float kLightMarginM = 0.05f;

// The sun's orthographic view, fitted to the casters (the solid capsules) as the sun sees them.
struct LightFit {
    Matrix4f view;       // world -> light space, metres; looks at the casters' centre
    Matrix4f view_proj;  // world -> the shadow map's clip space
    // The casters' bounds in light space, metres, without the margin (both zero without casters).
    Vector3f lo, hi;
    // The depth range, metres along the sun's rays: it spans just the casters, so the depth bias
    // is small in metres; receivers beyond it (the floor) compare at depth 1, shadowed wherever
    // a caster was drawn.
    float near_m = 0, far_m = 0;
};

LightFit FitLight(const scene::FrameScene& scene, const SkyLook& look, GLsizei solid_count) {
    Vector3f center = Vector3f::Zero();
    for (const scene::Capsule& c : scene.capsules) {
        if (c.opacity >= 1.0f) center += 0.5f * (c.start + c.end);
    }
    if (solid_count > 0) center /= static_cast<float>(solid_count);
    const Vector3f light_up =
        std::abs(look.sun_dir.y()) > 0.99f ? Vector3f::UnitZ() : Vector3f::UnitY();
    LightFit light;
    light.view = LookAt(center + look.sun_dir * 50.f, center, light_up);
    Eigen::Vector3f lo(1e30f, 1e30f, 1e30f), hi(-1e30f, -1e30f, -1e30f);
    for (const scene::Capsule& c : scene.capsules) {
        if (c.opacity < 1.0f) continue;
        for (const Vector3f& p : {c.start, c.end}) {
            const Vector3f q = (light.view * p.homogeneous()).head<3>();
            lo = lo.cwiseMin(q - Vector3f::Constant(c.MaxRadius()));
            hi = hi.cwiseMax(q + Vector3f::Constant(c.MaxRadius()));
        }
    }
    if (solid_count == 0) lo = hi = Vector3f::Zero();
    light.lo = lo;
    light.hi = hi;
    const float margin = kLightMarginM;
    light.near_m = -hi.z() - margin;
    light.far_m = -lo.z() + margin;
    const Matrix4f light_proj = Ortho(lo.x() - margin, hi.x() + margin, lo.y() - margin,
                                      hi.y() + margin, light.near_m, light.far_m);
    light.view_proj = light_proj * light.view;
    return light;
}

// The floor light map (floor_light.frag): the sun's and the sky's visibility on the floor
// under the casters, from each caster's closed-form occlusion.
//  - kSunTan: tan of the sun's angular radius (about 2.6 degrees: a soft sun, as a studio key
//    light; the real sun's 0.27 degrees gives hard shadows);
//  - kAoReachRadii: a caster darkens the floor within this many of its radii;
//  - kFloorLightSize: the map's side in texels; it spans the casters' reach at
//    kFloorLightMinTexelM metres a texel or coarser, with one cleared texel around it.
constexpr float kSunTan = 0.045f;
constexpr float kAoReachRadii = 4.0f;
constexpr float kAoStrength = 1.0f;
constexpr int kFloorLightSize = 512;
constexpr float kFloorLightMinTexelM = 0.008f;

// The rectangle of the floor (x, z, metres) a solid caster's shadow and sky occlusion can
// reach: a sphere carried along the sun's rays to the floor lies within (radius + the sun's
// half-width there) / sin(sun elevation) of where its centre lands, and the occlusion within
// kAoReachRadii radii of the axis. Empty for a translucent capsule.
Eigen::AlignedBox2f FloorReach(const scene::Capsule& c, const Vector3f& sun) {
    Eigen::AlignedBox2f reach;
    if (c.opacity < 1.0f) return reach;
    for (const auto& [p, r] : {std::pair{c.start, c.radius}, std::pair{c.end, c.EndRadius()}}) {
        const float ao = kAoReachRadii * c.MaxRadius();
        if (p.y() - r < ao) {
            reach.extend(Eigen::Vector2f(p.x() - ao, p.z() - ao));
            reach.extend(Eigen::Vector2f(p.x() + ao, p.z() + ao));
        }
        if (sun.y() <= 0.05f || p.y() + r <= 0.0f) continue;  // no shadow from a grazing sun
        const float along = std::max(p.y(), 0.0f) / sun.y();  // to the floor, on the sun's ray
        const Vector3f q = p - sun * along;
        const float half = (r + along * kSunTan) / sun.y();
        reach.extend(Eigen::Vector2f(q.x() - half, q.z() - half));
        reach.extend(Eigen::Vector2f(q.x() + half, q.z() + half));
    }
    return reach;
}

// Where this frame's floor light map lies: the casters' reach on the floor, with one texel of
// margin (cleared, so bilinear lookups at the edge read "unoccluded").
struct FloorLight {
    Eigen::AlignedBox2f reach;  // the casters' reach, clipped to the floor (metres)
    Eigen::Vector2f origin;     // floor (x, z) at texel (0, 0)'s corner
    float texel_m = 0;
    int width = 0, height = 0;  // texels drawn and cleared
};

std::optional<FloorLight> PlanFloorLight(std::span<const Eigen::AlignedBox2f> reaches,
                                         const Eigen::AlignedBox2f& floor_box) {
    Eigen::AlignedBox2f all;
    for (const Eigen::AlignedBox2f& r : reaches) all.extend(r);
    if (all.isEmpty()) return std::nullopt;
    all = all.intersection(floor_box);
    if (all.isEmpty()) return std::nullopt;
    FloorLight light;
    light.reach = all;
    const Eigen::Vector2f size = all.sizes();
    light.texel_m = std::max(size.maxCoeff() / (kFloorLightSize - 2), kFloorLightMinTexelM);
    light.origin = all.min() - Eigen::Vector2f::Constant(light.texel_m);
    light.width =
        std::min(kFloorLightSize, static_cast<int>(std::ceil(size.x() / light.texel_m)) + 2);
    light.height =
        std::min(kFloorLightSize, static_cast<int>(std::ceil(size.y() / light.texel_m)) + 2);
    return light;
}

// The pixels of a `w` x `h` image that the capsules, their shadows and their occlusion of the
// floor can cover: the union of each capsule's projected box and of its floor reach. The floor
// under the casters and the actors are drawn scissored to this rectangle, so no pixel outside
// it ever differs from the background.
PixelRect DrawnRect(const scene::FrameScene& scene, std::span<const Eigen::AlignedBox2f> reaches,
                    const Matrix4f& view_proj, int w, int h) {
    PixelRect drawn;
    for (const scene::Capsule& c : scene.capsules) {
        Eigen::AlignedBox3f body;
        for (const Vector3f& p : {c.start, c.end}) {
            body.extend(p - Vector3f::Constant(c.MaxRadius()));
            body.extend(p + Vector3f::Constant(c.MaxRadius()));
        }
        drawn = core::Union(drawn, ProjectBox(body, view_proj, w, h));
    }
    for (const Eigen::AlignedBox2f& r : reaches) {
        if (r.isEmpty()) continue;
        const Eigen::AlignedBox3f floor(Vector3f(r.min().x(), 0.f, r.min().y()),
                                        Vector3f(r.max().x(), 0.f, r.max().y()));
        drawn = core::Union(drawn, ProjectBox(floor, view_proj, w, h));
    }
    return drawn;
}

// The programs actor.frag is compiled into, by ACTOR_PASS (see actor.frag): which of a
// capsule's fragments each keeps, and what it writes.
enum ActorPass {
    kAllSamples,   // multisampling: every fragment, shaded
    kWinner,       // the fully covered pixels: which capsule's true surface is nearest, its
                   // depth and stencil 1 (then deferred shading)
    kEdges,        // analytic antialiasing: the partly covered pixels, blended
    kGhostColour,  // a ghost's colour over its own depth
    kGhostDepth,   // a ghost's depth wherever it covers half a pixel or more
    kActorPassCount
};

}  // namespace

// Owned by the Renderer; every GL object is created in Create and lives as long as it.
struct Renderer::State {
    ShaderLibrary shaders;
    // actor[pass]: actor.frag compiled for each ACTOR_PASS (see ActorPass); actor_deferred
    // shades the covered pixels as the winner pass picked.
    std::array<gl::Program, kActorPassCount> actor;
    gl::Program edge_ring_program;  // the edges (kEdges) of the capsules away from the eye
    gl::Program actor_deferred;
    gl::Program sky, shadow;
    gl::Program floor_lit;       // the background's floor: no shadow lookups
    gl::Program floor_shadowed;  // the floor where shadows can fall, drawn every frame
    gl::VertexArray actor_vao;
    gl::Buffer mesh_vertices, mesh_indices;
    gl::Buffer instances;         // instance_capacity Instances (ReserveInstances)
    gl::Texture no_winner;        // the winner target's size, kNoWinner everywhere (analytic)
    gl::Texture instance_texels;  // a buffer texture of `instances` (kTexelsPerInstance each)
    std::size_t instance_capacity = 0;
    CapsuleMesh shadow_mesh;  // finer, and close to the surface: its depth is the caster's
    CapsuleMesh actor_mesh;   // coarse and inflated (fine, not inflated with multisampling)
    // The ghosts' (translucent capsules: ghost actors, trails, contact marks): coarser still,
    // since trails bring hundreds of thin ones a frame and llvmpipe pays per triangle.
    CapsuleMesh ghost_mesh;
    CapsuleMesh edge_ring;  // the analytic edges' band along each outline (actor.vert, EDGE_RING)
    gl::VertexArray empty_vao;  // for attribute-less draws (floor, sky)
    // Main target: msaa_color only with multisampling; msaa_depth is single-sampled (and
    // attached to resolved_fbo) without it.
    gl::Texture msaa_color, msaa_depth, resolved_color, shadow_depth;
    gl::Texture sky_panorama, sky_cube, floor_texture;  // each only when its setting is given
    std::optional<Vector3f> image_horizon;  // an image sky's mean colour at the horizon (linear)
    // The cached background (sky and unshadowed floor) and the view it was rendered for; without
    // background_has_floor the sky alone (at depth 1), for a camera that moves without turning,
    // whose frames draw the floor in the main pass (UpdateBackground).
    gl::Texture background_color, background_depth;
    gl::Framebuffer background_fbo;
    std::optional<BackgroundKey> background_key;
    std::optional<SkyKey> background_sky;
    bool background_has_floor = false;
    gl::Framebuffer msaa_fbo, resolved_fbo, shadow_fbo;  // msaa_fbo only with multisampling
    // Without multisampling: the winner pass's target, each covered pixel's nearest capsule
    // (R16UI instance index) by its true surface's depth, with the main depth and stencil.
    gl::Texture winner_id;
    gl::Framebuffer winner_fbo;
    // With profile_passes, where the query is supported: the fragment shader invocations of the
    // pass under way (always active, from Create on; EndPass ends it and begins it again).
    gl::Query fragment_query;
    std::vector<Instance> staging;  // this frame's instances; capacity kMaxCapsules
    GLsizei solid_count = 0;        // staging[0, solid_count) are solid, the rest translucent
    // The solid instances whose edges the ring draws, and those whose edges the mesh draws: runs
    // of consecutive staging indices (first, count), in staging order, so that each pass draws
    // only its own capsules, in the order of the instances.
    std::vector<InstanceRun> ring_runs;
    std::vector<InstanceRun> mesh_edge_runs;
    // The floor light map (RGBA8: r sun, a sky visibility), its program and quads: per solid
    // staged capsule its floor reach (x0, z0, x1, z1), in staging order.
    gl::Program floor_light;
    gl::Texture floor_light_map;
    gl::Framebuffer floor_light_fbo;
    gl::Buffer reach_buffer;
    gl::VertexArray floor_light_vao;
    std::vector<Eigen::AlignedBox2f> reaches;
    std::vector<float> reach_quads;  // the same, as uploaded
};

// One frame's plan, computed on the CPU before any drawing (PlanFrame), except `dirty`, which
// depends on the cached background (BeginMainPass). Matrices map world metres to clip space.
struct Renderer::Frame {
    SkyLook look;
    LightFit light;
    GLsizei count = 0;                      // capsules staged this frame
    GLsizei solid_count = 0;                // of which solid (drawn first, cast shadows)
    Matrix4f view_proj;                     // the camera, flipped in y so rows read back top-down
    SkyKey sky;                             // the sky's view (SkyInverseViewProjection)
    Vector3f eye;                           // the camera's position, metres
    bool msaa = false;                      // multisampled main target (the kMsaa modes)
    GLuint target = 0;                      // the main pass's framebuffer: msaa_fbo or resolved_fbo
    Eigen::AlignedBox2f floor_box;          // the floor's x, z extent, metres
    std::optional<FloorLight> floor_light;  // where casters shadow or occlude the floor
    PixelRect drawn;  // the pixels this frame's actors and floor light can cover (empty: none)
    PixelRect dirty;  // the pixels that differ from the background: drawn and previously drawn
};

int SampleCount(Antialiasing aa) {
    switch (aa) {
        case Antialiasing::kMsaa2:
            return 2;
        case Antialiasing::kMsaa4:
            return 4;
        case Antialiasing::kMsaa8:
            return 8;
        case Antialiasing::kAnalytic:
        case Antialiasing::kNone:
            break;
    }
    return 1;
}

namespace {

core::Error SettingError(std::string message) {
    return core::Error(core::ErrorKind::kUsage, std::move(message));
}

bool InUnitRange(const Eigen::Vector3f& color) {
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(color[i]) || color[i] < 0.0f || color[i] > 1.0f) return false;
    }
    return true;
}

}  // namespace

core::Expected<void> RenderSettings::Validate() const {
    for (const auto& [name, size] : {std::pair{"width", width}, std::pair{"height", height}}) {
        if (size < kMinImageSize || size > kMaxImageSize) {
            return SettingError(fmt::format("{} {} is outside {}..{} pixels", name, size,
                                            kMinImageSize, kMaxImageSize));
        }
    }
    if (shadow_map_size < kMinShadowMap || shadow_map_size > kMaxShadowMap) {
        return SettingError(fmt::format("shadow map size {} is outside {}..{} texels",
                                        shadow_map_size, kMinShadowMap, kMaxShadowMap));
    }
    if (!std::isfinite(floor_tile_m) || !(floor_tile_m > 0.0f)) {
        return SettingError(
            fmt::format("floor tile size {} m is not a finite length above 0", floor_tile_m));
    }
    for (const auto& [name, color] :
         {std::pair{"a", &floor_color_a}, std::pair{"b", &floor_color_b}}) {
        if (!InUnitRange(*color)) {
            return SettingError(fmt::format("floor colour {} ({}, {}, {}) is outside 0..1", name,
                                            color->x(), color->y(), color->z()));
        }
    }
    return {};
}

Renderer::Renderer(RenderSettings settings) : settings_(std::move(settings)) {}
Renderer::~Renderer() = default;

namespace {

// The files one shader stage is made of: shared snippets first, the stage's own file last.
using StageFiles = std::vector<const char*>;

// Builds a program from shaders/ files. Each stage is "#version 450 core", then `defines`
// (#define lines choosing the program's variant), then its files. Variants are compiled rather
// than chosen by uniforms at run time: llvmpipe executes both sides of a branch (masked), so a
// texture lookup behind an untaken `if` still costs its full price on every pixel.
core::Expected<gl::Program> Build(const ShaderLibrary& lib, const char* name,
                                  const std::string& defines, const StageFiles& vs_files,
                                  const StageFiles& fs_files) {
    auto stage = [&](const StageFiles& files) -> core::Expected<std::string> {
        std::string text = "#version 450 core\n" + defines;
        for (const char* part : files) {
            MOCAP_ASSIGN_OR_RETURN(const std::string source, lib.Get(part));
            text += source;
        }
        return text;
    };
    MOCAP_ASSIGN_OR_RETURN(const std::string vs, stage(vs_files));
    MOCAP_ASSIGN_OR_RETURN(const std::string fs, stage(fs_files));
    return gl::BuildProgram(name, vs, fs);
}

GLint Loc(const gl::Program& p, const char* name) {
    return gl::fn().GetUniformLocation(p.id(), name);
}
void Set(const gl::Program& p, const char* name, const Matrix4f& m) {
    gl::fn().ProgramUniformMatrix4fv(p.id(), Loc(p, name), 1, GL_FALSE, m.data());
}
void Set(const gl::Program& p, const char* name, const Eigen::Matrix3f& m) {
    gl::fn().ProgramUniformMatrix3fv(p.id(), Loc(p, name), 1, GL_FALSE, m.data());
}
void Set(const gl::Program& p, const char* name, const Vector3f& v) {
    gl::fn().ProgramUniform3fv(p.id(), Loc(p, name), 1, v.data());
}
void Set(const gl::Program& p, const char* name, const Eigen::Vector2f& v) {
    gl::fn().ProgramUniform2fv(p.id(), Loc(p, name), 1, v.data());
}
void Set(const gl::Program& p, const char* name, float v) {
    gl::fn().ProgramUniform1f(p.id(), Loc(p, name), v);
}
void SetInt(const gl::Program& p, const char* name, int v) {
    gl::fn().ProgramUniform1i(p.id(), Loc(p, name), v);
}

// Draws `n` capsule instances from `first` with `mesh` (the capsule VAO bound).
void DrawCapsules(const CapsuleMesh& mesh, GLsizei first, GLsizei n) {
    gl::fn().DrawElementsInstancedBaseInstance(
        GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_SHORT,
        reinterpret_cast<const void*>(mesh.first_index_bytes), n, static_cast<GLuint>(first));
}

// Adds instance `index` (above every index in `runs`) to the runs: the last one grows if it
// ends just before it.
void AppendToRuns(std::vector<InstanceRun>* runs, GLsizei index) {
    if (!runs->empty() && runs->back().first + runs->back().count == index) {
        ++runs->back().count;
    } else {
        runs->push_back({index, 1});
    }
}

// Draws `mesh` for each run's instances with `program`, the runs in order.
void DrawRunsWith(const gl::Program& program, const CapsuleMesh& mesh,
                  std::span<const InstanceRun> runs) {
    if (runs.empty()) return;
    gl::fn().UseProgram(program.id());
    for (const InstanceRun& run : runs) DrawCapsules(mesh, run.first, run.count);
}

// Draws the floor quad `corners` with a floor program (attribute-less: `empty_vao`).
void DrawFloorQuad(const gl::Program& program, const gl::VertexArray& empty_vao,
                   const FloorQuad& corners) {
    const gl::Functions& f = gl::fn();
    f.UseProgram(program.id());
    f.BindVertexArray(empty_vao.id());
    f.ProgramUniform2fv(program.id(), Loc(program, "u_floor_corners"), 4, corners[0].data());
    f.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

// Makes `program` current and draws `n` capsule instances from `first` with `mesh`.
void DrawCapsulesWith(const gl::Program& program, const CapsuleMesh& mesh, GLsizei first,
                      GLsizei n) {
    gl::fn().UseProgram(program.id());
    DrawCapsules(mesh, first, n);
}

// Blending by source alpha (colour only; destination alpha kept) with depth writes off, or no
// blending with depth writes on; either way depth tested with `depth_func`.
void SetBlending(bool on, GLenum depth_func) {
    const gl::Functions& f = gl::fn();
    f.DepthFunc(depth_func);
    f.DepthMask(on ? GL_FALSE : GL_TRUE);
    if (!on) return f.Disable(GL_BLEND);
    f.Enable(GL_BLEND);
    f.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
}

// Copies `rect` of framebuffer `from` into the same pixels of `to` (the buffers in `mask`): a
// memory copy on llvmpipe for same-format buffers. The scissor, when on, bounds it too.
void CopyRect(GLuint from, GLuint to, const PixelRect& rect, GLbitfield mask) {
    gl::fn().BlitNamedFramebuffer(from, to, rect.x0, rect.y0, rect.x1, rect.y1, rect.x0, rect.y0,
                                  rect.x1, rect.y1, mask, GL_NEAREST);
}

struct ProgramSpec {
    gl::Program* out;
    const char* name;
    std::string defines;
    StageFiles vs, fs;
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// Create and its steps.

core::Expected<std::unique_ptr<Renderer>> Renderer::Create(const RenderSettings& settings) {
    MOCAP_TRY(settings.Validate());
    // Multisampling beyond what the driver offers leaves the framebuffer incomplete: say so.
    GLint max_samples = 0;
    gl::fn().GetIntegerv(GL_MAX_SAMPLES, &max_samples);
    if (SampleCount(settings.antialiasing) > std::max(max_samples, 1)) {
        return core::Error(
            core::ErrorKind::kUsage,
            fmt::format("{} samples per pixel asked, but this OpenGL ({}) offers "
                        "at most {} (expected --aa msaa{} or fewer, or analytic)",
                        SampleCount(settings.antialiasing),
                        reinterpret_cast<const char*>(gl::fn().GetString(GL_RENDERER)), max_samples,
                        max_samples));
    }
    // The deferred shading fetches each instance as texels of a buffer texture.
    GLint max_texels = 0;
    gl::fn().GetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &max_texels);
    if (max_texels < kTexelsPerInstance * kMaxCapsules) {
        return core::Error(
            core::ErrorKind::kGl,
            fmt::format("this OpenGL ({}) holds {} texels in a buffer texture, "
                        "expected at least {}",
                        reinterpret_cast<const char*>(gl::fn().GetString(GL_RENDERER)), max_texels,
                        kTexelsPerInstance * kMaxCapsules));
    }
    std::unique_ptr<Renderer> r(new Renderer(settings));
    r->state_ = std::make_unique<State>();
    State& s = *r->state_;
    s.shaders = ShaderLibrary(settings.shader_dir);
    MOCAP_TRY(r->BuildPrograms());
    r->CreateCapsuleMeshes();
    r->CreateMainTargets();
    r->CreateBackgroundTarget();
    r->CreateShadowMap();
    r->CreateFloorLightMap();
    MOCAP_TRY(r->CheckFramebuffers());
    if (settings.sky_panorama) {
        r->UploadSkyPanorama();
    } else if (settings.sky_faces.size() == 6) {
        MOCAP_TRY(r->UploadSkyCube());
    }
    if (settings.floor_texture) r->UploadFloorTexture();
    // The GL textures hold the images now: the renderer's copies are emptied (kept present, as
    // they say which sky and floor to draw), since an image sky can be hundreds of MB.
    if (r->settings_.sky_panorama) *r->settings_.sky_panorama = core::FloatImage();
    for (core::FloatImage& face : r->settings_.sky_faces) face = core::FloatImage();
    if (r->settings_.floor_texture) *r->settings_.floor_texture = core::Image();
    s.staging.reserve(kMaxCapsules);
    s.reaches.reserve(kMaxCapsules);
    s.reach_quads.reserve(4 * kMaxCapsules);
    MOCAP_TRY(gl::CheckError("while creating the renderer"));
    if (settings.profile_passes) {
        // Pipeline statistics are an extension in a 4.5 context: without them, no count. Left
        // active: the first frame's first EndPass ends it and drops what it counted.
        const gl::Functions& f = gl::fn();
        gl::Query query = gl::Query::Create();
        f.BeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS, query.id());
        if (f.GetError() == GL_NO_ERROR) r->state_->fragment_query = std::move(query);
    }
    return r;
}

// The five programs, and the uniforms that depend only on the settings.
core::Expected<void> Renderer::BuildPrograms() {
    State& s = *state_;
    const RenderSettings& settings = settings_;
    // SKY_MODE in sky.frag: 0 analytic, 1 panorama, 2 cubemap.
    const int sky_mode = settings.sky_panorama ? 1 : settings.sky_faces.size() == 6 ? 2 : 0;
    const std::string floor_defines =
        fmt::format("#define FLOOR_TEXTURED {}\n", settings.floor_texture ? 1 : 0);
    std::vector<ProgramSpec> programs = {
        {&s.floor_lit,
         "floor",
         floor_defines + "#define FLOOR_SHADOWED 0\n",
         {"floor.vert"},
         {"common.glsl", "floor.frag"}},
        {&s.floor_shadowed,
         "floor",
         floor_defines + "#define FLOOR_SHADOWED 1\n",
         {"floor.vert"},
         {"common.glsl", "floor.frag"}},
        {&s.sky, "sky", fmt::format("#define SKY_MODE {}\n", sky_mode), {"sky.vert"}, {"sky.frag"}},
        {&s.floor_light,
         "floor_light",
         "",
         {"floor_light.vert"},
         {"capsule.glsl", "floor_light.frag"}},
        {&s.shadow,
         "shadow",
         "",
         {"capsule.glsl", "shadow.vert"},
         {"capsule.glsl", "shadow.frag"}}};
    for (int pass = 0; pass < kActorPassCount; ++pass) {
        programs.push_back({&s.actor[pass],
                            "actor",
                            // The edges' partly covered pixels take one shadow lookup
                            // (common.glsl, SHADOW_LOOKUPS).
                            fmt::format("#define ACTOR_PASS {}\n{}", pass,
                                        pass == kEdges ? "#define SHADOW_LOOKUPS 1\n" : ""),
                            {"capsule.glsl", "actor.vert"},
                            {"capsule.glsl", "common.glsl", "actor_shading.glsl", "actor.frag"}});
    }
    programs.push_back(
        {&s.edge_ring_program,
         "actor",
         fmt::format("#define ACTOR_PASS {}\n#define SHADOW_LOOKUPS 1\n#define EDGE_RING 1\n",
                     static_cast<int>(kEdges)),
         {"capsule.glsl", "actor.vert"},
         {"capsule.glsl", "common.glsl", "actor_shading.glsl", "actor.frag"}});
    programs.push_back(
        {&s.actor_deferred,
         "actor_deferred",
         "",
         {"sky.vert"},
         {"capsule.glsl", "common.glsl", "actor_shading.glsl", "actor_deferred.frag"}});
    for (const ProgramSpec& p : programs) {
        MOCAP_ASSIGN_OR_RETURN(*p.out, Build(s.shaders, p.name, p.defines, p.vs, p.fs));
    }
    SetInt(s.floor_shadowed, "u_floor_light", 4);
    Set(s.floor_light, "u_sun_tan", kSunTan);
    Set(s.floor_light, "u_ao_reach", kAoReachRadii);
    Set(s.floor_light, "u_ao_strength", kAoStrength);
    for (const gl::Program* p : {&s.floor_lit, &s.floor_shadowed}) {
        SetInt(*p, "u_floor_texture", 1);
        Set(*p, "u_floor_tile", settings.floor_tile_m);
        Set(*p, "u_floor_color_a", settings.floor_color_a);
        Set(*p, "u_floor_color_b", settings.floor_color_b);
    }
    return {};
}

// The capsule meshes (one shared vertex and index buffer), the instance buffer and the VAOs.
void Renderer::CreateCapsuleMeshes() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    std::vector<MeshVertex> vertices;
    std::vector<std::uint16_t> indices;
    s.actor_mesh = AppendCapsuleMesh(8, 2, &vertices, &indices);
    // The shadow pass keeps the mesh's own depth (no ray tracing: a test before the shader
    // saves the work), so a finer mesh, halfway between inscribed and circumscribed: its faces
    // and vertices are within 3.5% of the radius of the true surface (2 mm on a limb, 4 on the
    // head), inside the shadow bias (kShadowBiasM) and under a shadow-map texel.
    s.shadow_mesh = AppendCapsuleMesh(12, 3, &vertices, &indices);
    s.shadow_mesh.inflate = 0.5f * (1.0f + s.shadow_mesh.inflate);
    s.ghost_mesh = AppendCapsuleMesh(6, 1, &vertices, &indices);
    s.edge_ring = AppendEdgeRing(&vertices, &indices);
    if (SampleCount(settings_.antialiasing) > 1) {
        // Multisampling antialiases the mesh's own edges: they are the silhouette, so a fine
        // mesh, drawn as it is.
        s.actor_mesh = AppendCapsuleMesh(16, 4, &vertices, &indices);
        s.actor_mesh.inflate = 1.0f;
    }
    Set(s.shadow, "u_mesh_inflate", s.shadow_mesh.inflate);
    for (const gl::Program& p : s.actor) Set(p, "u_mesh_inflate", s.actor_mesh.inflate);
    if (SampleCount(settings_.antialiasing) > 1) {
        s.ghost_mesh = s.actor_mesh;  // multisampled ghosts need the fine mesh's own edges
    } else {
        for (const int pass : {kGhostDepth, kGhostColour}) {
            Set(s.actor[pass], "u_mesh_inflate", s.ghost_mesh.inflate);
        }
    }
    SetInt(s.actor_deferred, "u_winner", 5);
    SetInt(s.actor_deferred, "u_instance_texels", 7);
    SetInt(s.actor[kEdges], "u_winner_depth", 6);
    SetInt(s.edge_ring_program, "u_winner_depth", 6);
    SetInt(s.edge_ring_program, "u_winner", 5);
    Set(s.edge_ring_program, "u_ring_step", static_cast<float>(math::kPi / kRingCapSteps));
    Set(s.edge_ring_program, "u_viewport",
        Eigen::Vector2f(static_cast<float>(settings_.width), static_cast<float>(settings_.height)));
    s.mesh_vertices = gl::CreateBuffer(vertices.size() * sizeof(MeshVertex), vertices.data(), 0);
    s.mesh_indices = gl::CreateBuffer(indices.size() * 2, indices.data(), 0);
    s.actor_vao = gl::VertexArray::Create();
    const GLuint vao = s.actor_vao.id();
    f.VertexArrayVertexBuffer(vao, 0, s.mesh_vertices.id(), 0, sizeof(MeshVertex));
    f.VertexArrayBindingDivisor(vao, 1, 1);
    f.VertexArrayElementBuffer(vao, s.mesh_indices.id());
    auto attrib = [&](GLuint index, GLint size, GLuint offset, GLuint binding) {
        f.EnableVertexArrayAttrib(vao, index);
        f.VertexArrayAttribFormat(vao, index, size, GL_FLOAT, GL_FALSE, offset);
        f.VertexArrayAttribBinding(vao, index, binding);
    };
    attrib(0, 3, offsetof(MeshVertex, unit), 0);
    attrib(1, 1, offsetof(MeshVertex, end), 0);
    attrib(2, 4, offsetof(Instance, start), 1);
    attrib(3, 4, offsetof(Instance, end), 1);
    attrib(4, 4, offsetof(Instance, color), 1);
    attrib(5, 2, offsetof(Instance, extra), 1);
    attrib(6, 4, offsetof(Instance, start_color), 1);
    s.empty_vao = gl::VertexArray::Create();
}

// The resolved target (read back), and the multisampled one it is resolved from; without
// multisampling the main pass draws into the resolved target, with a single-sampled depth.
void Renderer::CreateMainTargets() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const int w = settings_.width, h = settings_.height, n = SampleCount(settings_.antialiasing);
    const GLenum color_format = settings_.linear_float ? GL_RGBA16F : GL_SRGB8_ALPHA8;
    s.resolved_color = gl::CreateTexture(GL_TEXTURE_2D);
    f.TextureStorage2D(s.resolved_color.id(), 1, color_format, w, h);
    s.resolved_fbo = gl::Framebuffer::Create();
    f.NamedFramebufferTexture(s.resolved_fbo.id(), GL_COLOR_ATTACHMENT0, s.resolved_color.id(), 0);
    if (n > 1) {
        s.msaa_color = gl::CreateTexture(GL_TEXTURE_2D_MULTISAMPLE);
        f.TextureStorage2DMultisample(s.msaa_color.id(), n, color_format, w, h, GL_TRUE);
        s.msaa_depth = gl::CreateTexture(GL_TEXTURE_2D_MULTISAMPLE);
        f.TextureStorage2DMultisample(s.msaa_depth.id(), n, GL_DEPTH_COMPONENT24, w, h, GL_TRUE);
        s.msaa_fbo = gl::Framebuffer::Create();
        f.NamedFramebufferTexture(s.msaa_fbo.id(), GL_COLOR_ATTACHMENT0, s.msaa_color.id(), 0);
        f.NamedFramebufferTexture(s.msaa_fbo.id(), GL_DEPTH_ATTACHMENT, s.msaa_depth.id(), 0);
    } else {
        // Depth and stencil: the stencil marks the covered pixels for the deferred shading.
        s.msaa_depth = gl::CreateTexture(GL_TEXTURE_2D);
        f.TextureStorage2D(s.msaa_depth.id(), 1, GL_DEPTH24_STENCIL8, w, h);
        f.NamedFramebufferTexture(s.resolved_fbo.id(), GL_DEPTH_STENCIL_ATTACHMENT,
                                  s.msaa_depth.id(), 0);
        s.winner_id = gl::CreateTexture(GL_TEXTURE_2D);
        // 16 bits hold every instance index (below kMaxCapsules).
        static_assert(kMaxCapsules <= kNoWinner);
        f.TextureStorage2D(s.winner_id.id(), 1, GL_R16UI, w, h);
        if (settings_.antialiasing == Antialiasing::kAnalytic) {  // only the edge ring reads it
            s.no_winner = gl::CreateTexture(GL_TEXTURE_2D);
            f.TextureStorage2D(s.no_winner.id(), 1, GL_R16UI, w, h);
            f.ClearTexImage(s.no_winner.id(), 0, GL_RED_INTEGER, GL_UNSIGNED_SHORT, &kNoWinner);
        }
        // An integer texture with a linear filter is incomplete (and reads 0).
        f.TextureParameteri(s.winner_id.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        f.TextureParameteri(s.winner_id.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        s.winner_fbo = gl::Framebuffer::Create();
        f.NamedFramebufferTexture(s.winner_fbo.id(), GL_COLOR_ATTACHMENT0, s.winner_id.id(), 0);
        f.NamedFramebufferTexture(s.winner_fbo.id(), GL_DEPTH_STENCIL_ATTACHMENT, s.msaa_depth.id(),
                                  0);
    }
}

// The cached background: the same format and samples as the main target, so a copy between
// them is a plain blit.
void Renderer::CreateBackgroundTarget() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const int w = settings_.width, h = settings_.height, n = SampleCount(settings_.antialiasing);
    const GLenum color_format = settings_.linear_float ? GL_RGBA16F : GL_SRGB8_ALPHA8;
    s.background_fbo = gl::Framebuffer::Create();
    if (n > 1) {
        s.background_color = gl::CreateTexture(GL_TEXTURE_2D_MULTISAMPLE);
        f.TextureStorage2DMultisample(s.background_color.id(), n, color_format, w, h, GL_TRUE);
        s.background_depth = gl::CreateTexture(GL_TEXTURE_2D_MULTISAMPLE);
        f.TextureStorage2DMultisample(s.background_depth.id(), n, GL_DEPTH_COMPONENT24, w, h,
                                      GL_TRUE);
    } else {
        s.background_color = gl::CreateTexture(GL_TEXTURE_2D);
        f.TextureStorage2D(s.background_color.id(), 1, color_format, w, h);
        // The main target's format, so that depth blits between them are plain copies.
        s.background_depth = gl::CreateTexture(GL_TEXTURE_2D);
        f.TextureStorage2D(s.background_depth.id(), 1, GL_DEPTH24_STENCIL8, w, h);
    }
    f.NamedFramebufferTexture(s.background_fbo.id(), GL_COLOR_ATTACHMENT0, s.background_color.id(),
                              0);
    f.NamedFramebufferTexture(s.background_fbo.id(),
                              n > 1 ? GL_DEPTH_ATTACHMENT : GL_DEPTH_STENCIL_ATTACHMENT,
                              s.background_depth.id(), 0);
}

// The shadow map: shadow_map_size^2 depth texels, sampled with hardware depth comparison.
void Renderer::CreateShadowMap() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const int sm = settings_.shadow_map_size;
    s.shadow_depth = gl::CreateTexture(GL_TEXTURE_2D);
    f.TextureStorage2D(s.shadow_depth.id(), 1, GL_DEPTH_COMPONENT24, sm, sm);
    f.TextureParameteri(s.shadow_depth.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    f.TextureParameteri(s.shadow_depth.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    f.TextureParameteri(s.shadow_depth.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    f.TextureParameteri(s.shadow_depth.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    f.TextureParameteri(s.shadow_depth.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    f.TextureParameteri(s.shadow_depth.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    s.shadow_fbo = gl::Framebuffer::Create();
    f.NamedFramebufferTexture(s.shadow_fbo.id(), GL_DEPTH_ATTACHMENT, s.shadow_depth.id(), 0);
    f.NamedFramebufferDrawBuffer(s.shadow_fbo.id(), GL_NONE);
}

// The floor light map (see floor_light.frag), its framebuffer, and the quads' vertex array: the
// casters' ends from the instance buffer, their floor reach from reach_buffer.
void Renderer::CreateFloorLightMap() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    s.floor_light_map = gl::CreateTexture(GL_TEXTURE_2D);
    f.TextureStorage2D(s.floor_light_map.id(), 1, GL_RGBA8, kFloorLightSize, kFloorLightSize);
    f.TextureParameteri(s.floor_light_map.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    f.TextureParameteri(s.floor_light_map.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    f.TextureParameteri(s.floor_light_map.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    f.TextureParameteri(s.floor_light_map.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    s.floor_light_fbo = gl::Framebuffer::Create();
    f.NamedFramebufferTexture(s.floor_light_fbo.id(), GL_COLOR_ATTACHMENT0, s.floor_light_map.id(),
                              0);
    s.floor_light_vao = gl::VertexArray::Create();
    const GLuint vao = s.floor_light_vao.id();
    f.VertexArrayBindingDivisor(vao, 0, 1);
    f.VertexArrayBindingDivisor(vao, 1, 1);
    auto attrib = [&](GLuint index, GLuint offset, GLuint binding) {
        f.EnableVertexArrayAttrib(vao, index);
        f.VertexArrayAttribFormat(vao, index, 4, GL_FLOAT, GL_FALSE, offset);
        f.VertexArrayAttribBinding(vao, index, binding);
    };
    attrib(2, offsetof(Instance, start), 0);
    attrib(3, offsetof(Instance, end), 0);
    attrib(7, 0, 1);
}

core::Expected<void> Renderer::CheckFramebuffers() const {
    const State& s = *state_;
    const gl::Functions& f = gl::fn();
    for (const gl::Framebuffer* fb : {&s.resolved_fbo, &s.msaa_fbo, &s.shadow_fbo,
                                      &s.background_fbo, &s.floor_light_fbo, &s.winner_fbo}) {
        if (!*fb) continue;
        const GLenum status = f.CheckNamedFramebufferStatus(fb->id(), GL_FRAMEBUFFER);
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            // An attachment Mesa could not allocate leaves the framebuffer incomplete.
            if (f.GetError() == GL_OUT_OF_MEMORY) {
                return core::Error(core::ErrorKind::kOutput,
                                   fmt::format("out of memory (OpenGL) for the {}x{} framebuffers "
                                               "(no output was kept)",
                                               settings_.width, settings_.height));
            }
            return core::Error(core::ErrorKind::kGl,
                               fmt::format("framebuffer incomplete (status 0x{:04x}) at {}x{} "
                                           "with {} samples",
                                           status, settings_.width, settings_.height,
                                           SampleCount(settings_.antialiasing)));
        }
    }
    return {};
}

// The equirectangular sky (linear, half float) and its horizon colour: the mean of its middle
// row, which the floor fades into.
void Renderer::UploadSkyPanorama() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const core::FloatImage& img = *settings_.sky_panorama;
    s.sky_panorama = gl::CreateTexture(GL_TEXTURE_2D);
    f.TextureStorage2D(s.sky_panorama.id(), 1, GL_RGBA16F, img.width(), img.height());
    f.TextureSubImage2D(s.sky_panorama.id(), 0, 0, 0, img.width(), img.height(), GL_RGBA, GL_FLOAT,
                        img.data());
    f.TextureParameteri(s.sky_panorama.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    f.TextureParameteri(s.sky_panorama.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    f.TextureParameteri(s.sky_panorama.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    Vector3f sum = Vector3f::Zero();
    const float* row = img.data() + static_cast<std::size_t>(img.height() / 2) * img.width() * 4;
    for (int x = 0; x < img.width(); ++x)
        sum += Vector3f(row[x * 4], row[x * 4 + 1], row[x * 4 + 2]);
    s.image_horizon = sum / static_cast<float>(img.width());
}

// The six-face sky (linear, half float; faces square and of one size, else kInput) and its
// horizon colour: the mean of the middle rows of the four side faces.
core::Expected<void> Renderer::UploadSkyCube() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const std::vector<core::FloatImage>& faces = settings_.sky_faces;
    const int size = faces[0].width();
    for (const core::FloatImage& face : faces) {
        if (face.width() != size || face.height() != size) {
            return core::Error(core::ErrorKind::kInput,
                               "cubemap faces must be square and all the same size");
        }
    }
    s.sky_cube = gl::CreateTexture(GL_TEXTURE_CUBE_MAP);
    f.TextureStorage2D(s.sky_cube.id(), 1, GL_RGBA16F, size, size);
    for (int face = 0; face < 6; ++face) {
        f.TextureSubImage3D(s.sky_cube.id(), 0, 0, 0, face, size, size, 1, GL_RGBA, GL_FLOAT,
                            faces[face].data());
    }
    f.TextureParameteri(s.sky_cube.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    f.Enable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    Vector3f sum = Vector3f::Zero();
    for (int face : {0, 1, 4, 5}) {
        const float* row = faces[face].data() + static_cast<std::size_t>(size / 2) * size * 4;
        for (int x = 0; x < size; ++x) sum += Vector3f(row[x * 4], row[x * 4 + 1], row[x * 4 + 2]);
    }
    s.image_horizon = sum / static_cast<float>(4 * size);
    return {};
}

// The floor texture (sRGB, mipmapped, repeating).
void Renderer::UploadFloorTexture() {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const core::Image& img = *settings_.floor_texture;
    int levels = 1;
    while ((std::max(img.width(), img.height()) >> levels) > 0) ++levels;
    s.floor_texture = gl::CreateTexture(GL_TEXTURE_2D);
    f.TextureStorage2D(s.floor_texture.id(), levels, GL_SRGB8_ALPHA8, img.width(), img.height());
    f.TextureSubImage2D(s.floor_texture.id(), 0, 0, 0, img.width(), img.height(), GL_RGBA,
                        GL_UNSIGNED_BYTE, img.data());
    f.GenerateTextureMipmap(s.floor_texture.id());
    f.TextureParameteri(s.floor_texture.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    f.TextureParameteri(s.floor_texture.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
    f.TextureParameteri(s.floor_texture.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
}

// ---------------------------------------------------------------------------------------------
// Rendering a frame.

core::Expected<void> Renderer::Render(const scene::FrameScene& scene, core::Image* image) {
    CHECK(!settings_.linear_float);
    MOCAP_TRY(Draw(scene));
    const int w = settings_.width, h = settings_.height;
    if (image->width() != w || image->height() != h) *image = core::Image(w, h);
    return ReadBack({0, 0, w, h}, GL_UNSIGNED_BYTE, image->data(), w);
}

// Draw leaves the whole frame in the resolved target (everything outside the drawn rectangle
// is the background), so any rectangle of it reads back right.
core::Expected<core::PixelRect> Renderer::RenderChanged(
    const scene::FrameScene& scene, core::Image* image,
    const std::optional<FrameFootprint>& previous) {
    CHECK(!settings_.linear_float);
    MOCAP_TRY(Draw(scene));
    const int w = settings_.width, h = settings_.height;
    const FrameFootprint& now = *last_footprint_;
    const PixelRect changed = previous && previous->background == now.background
                                  ? core::Union(now.drawn, previous->drawn)
                                  : PixelRect{0, 0, w, h};
    image->Resize(changed.width(), changed.height());
    MOCAP_TRY(ReadBack(changed, GL_UNSIGNED_BYTE, image->data(), changed.width()));
    return changed;
}

FrameFootprint Renderer::Footprint(const scene::FrameScene& scene) const {
    FrameFootprint footprint{BackgroundKeyOf(scene), {}};
    if (scene.capsules.empty()) return footprint;
    const int w = settings_.width, h = settings_.height;
    const Vector3f sun = LookOf(scene.sky).sun_dir;
    std::vector<Eigen::AlignedBox2f> reaches;  // empty for the translucent capsules
    for (const scene::Capsule& c : scene.capsules) reaches.push_back(FloorReach(c, sun));
    footprint.drawn = DrawnRect(scene, reaches, ViewProjection(scene.camera, w, h), w, h);
    return footprint;
}

core::Expected<void> Renderer::RenderLinear(const scene::FrameScene& scene,
                                            core::FloatImage* image) {
    CHECK(settings_.linear_float);
    MOCAP_TRY(Draw(scene));
    const int w = settings_.width, h = settings_.height;
    if (image->width() != w || image->height() != h) *image = core::FloatImage(w, h);
    return ReadBack({0, 0, w, h}, GL_FLOAT, image->data(), w);
}

// Straight into the caller's memory: on llvmpipe a pixel buffer object would only add a copy
// (mapping it waits for the same rendering). The rectangle's top-left pixel goes to `out`, and
// its rows `row_pixels` apart (the pack row length).
core::Expected<void> Renderer::ReadBack(const PixelRect& rect, GLenum type, void* out,
                                        int row_pixels) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    f.Finish();  // the drawing done first, so that the time below is the copy's
    core::ThreadCpuTimer timer(&readback_cpu_s_);
    if (rect.empty()) return {};
    f.BindFramebuffer(GL_READ_FRAMEBUFFER, s.resolved_fbo.id());
    f.PixelStorei(GL_PACK_ALIGNMENT, 4);
    f.PixelStorei(GL_PACK_ROW_LENGTH, row_pixels);
    f.ReadPixels(rect.x0, rect.y0, rect.width(), rect.height(), GL_RGBA, type, out);
    f.PixelStorei(GL_PACK_ROW_LENGTH, 0);
    f.BindFramebuffer(GL_FRAMEBUFFER, 0);
    return gl::CheckError("while reading a frame back");
}

// The sky and the unshadowed floor depend only on the camera and the look, so they are rendered
// once into the background framebuffer and copied for every frame with the same camera (the
// fit, orbit and look-at rigs never move). Each frame then redraws only the floor under the
// shadow map's footprint (with shadows) and the actors, in the pixels that can differ from the
// background; a camera that moves without turning (the follow rig) keeps the sky and draws the
// whole floor again (UpdateBackground). Whichever way, a frame is identical whether or not its
// background was cached.
core::Expected<void> Renderer::Draw(const scene::FrameScene& scene) {
    EndPass(nullptr);
    MOCAP_TRY(StageCapsules(scene));
    Frame frame = PlanFrame(scene);
    EndPass("plan");
    DrawShadowPass(frame);
    EndPass("shadow");
    DrawFloorLight(frame);
    EndPass("floor light");
    SetFrameUniforms(frame, scene);
    const BackgroundUpdate background = UpdateBackground(frame, scene);
    BeginMainPass(background, &frame);
    EndPass("background");
    DrawShadowedFloor(frame);
    EndPass("shadowed floor");
    DrawActors(frame, scene);
    Resolve(frame);
    EndPass("resolve");
    MOCAP_TRY(gl::CheckError("while rendering a frame"));
    last_footprint_ = FrameFootprint{BackgroundKeyOf(scene), frame.drawn};
    return {};
}

// Fills the instance buffer: solid capsules first, then the translucent ones (ghosts), each
// group in scene order. Fails (kUsage) above kMaxCapsules.
core::Expected<void> Renderer::StageCapsules(const scene::FrameScene& scene) {
    State& s = *state_;
    if (scene.capsules.size() > static_cast<std::size_t>(kMaxCapsules)) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("the scene has {} capsules (the limit is {})",
                                       scene.capsules.size(), kMaxCapsules));
    }
    ReserveInstances(scene.capsules.size());
    s.staging.clear();
    s.ring_runs.clear();
    s.mesh_edge_runs.clear();
    const Vector3f eye = scene.camera.eye.cast<float>();
    const Vector3f forward = ViewForward(scene.camera);
    // The ring finds a capsule's outline on screen from its ends' centres, so both must lie well
    // in front of the eye; a capsule nearer than that keeps the mesh's edges.
    auto ring_edges = [&](const scene::Capsule& c) {
        const float margin =
            std::max(4.0f * c.MaxRadius(), 2.0f * static_cast<float>(scene.camera.near_m));
        if ((c.start - eye).dot(forward) - c.radius <= margin ||
            (c.end - eye).dot(forward) - c.EndRadius() <= margin) {
            return false;
        }
        // Nor one far off the view's axis, where an end sphere's outline on screen is an ellipse
        // longer than the ring's margins allow (beyond 25 degrees: 1 / cos 25 = 1.10).
        for (const Vector3f& end : {c.start, c.end}) {
            if ((end - eye).normalized().dot(forward) < kRingMaxOffAxisCos) return false;
        }
        // Nor a tapered one seen within 30 degrees of end-on: the closest approach slides along
        // its axis there, and the gap to it need not grow along the ring's search lines
        // (actor.vert), which then miss pixels it covers partly.
        const Vector3f axis = c.end - c.start;
        const Vector3f ray = (0.5f * (c.start + c.end) - eye).normalized();
        return c.radius == c.EndRadius() ||
               axis.cross(ray).norm() >= kRingMinSinFromEndOn * axis.norm();
    };
    for (const bool solid : {true, false}) {
        for (const scene::Capsule& c : scene.capsules) {
            if ((c.opacity >= 1.0f) != solid) continue;
            const auto index = static_cast<GLsizei>(s.staging.size());
            s.staging.push_back(
                {{c.start.x(), c.start.y(), c.start.z(), c.radius},
                 {c.end.x(), c.end.y(), c.end.z(), ShaderEndRadius(c)},
                 {c.color.x(), c.color.y(), c.color.z(), c.specular},
                 {c.start_color.x(), c.start_color.y(), c.start_color.z(), c.blend_m},
                 {std::min(c.opacity, 1.0f), static_cast<float>(index), 0.0f, 0.0f}});
            if (solid) AppendToRuns(ring_edges(c) ? &s.ring_runs : &s.mesh_edge_runs, index);
        }
        if (solid) s.solid_count = static_cast<GLsizei>(s.staging.size());
    }
    if (!s.staging.empty()) {
        gl::fn().NamedBufferSubData(s.instances.id(), 0, s.staging.size() * sizeof(Instance),
                                    s.staging.data());
    }
    const Vector3f sun = LookOf(scene.sky).sun_dir;
    s.reaches.clear();
    std::vector<float>& reach_quads = s.reach_quads;
    reach_quads.clear();
    for (const scene::Capsule& c : scene.capsules) {
        if (c.opacity < 1.0f) continue;
        s.reaches.push_back(FloorReach(c, sun));
        const Eigen::AlignedBox2f& r = s.reaches.back();
        // An empty reach is an inverted box: its quad has no area and draws nothing.
        reach_quads.insert(reach_quads.end(), {r.min().x(), r.min().y(), r.max().x(), r.max().y()});
    }
    if (!reach_quads.empty()) {
        gl::fn().NamedBufferSubData(s.reach_buffer.id(), 0, reach_quads.size() * sizeof(float),
                                    reach_quads.data());
    }
    return {};
}

// The instance and reach buffers hold `count` capsules or more: made (and bound to the VAOs)
// for the first frame, and again twice as large when a frame brings more. Sized to the scene
// rather than to kMaxCapsules, since llvmpipe allocates a buffer's memory whole.
void Renderer::ReserveInstances(std::size_t count) {
    State& s = *state_;
    if (s.instance_capacity >= count && s.instance_capacity > 0) return;
    const gl::Functions& f = gl::fn();
    std::size_t capacity = std::max<std::size_t>(s.instance_capacity, 256);
    while (capacity < count) capacity *= 2;
    s.instance_capacity = capacity;
    s.instances = gl::CreateBuffer(capacity * sizeof(Instance), nullptr, GL_DYNAMIC_STORAGE_BIT);
    s.instance_texels = gl::CreateTexture(GL_TEXTURE_BUFFER);
    f.TextureBuffer(s.instance_texels.id(), GL_RGBA32F, s.instances.id());
    s.reach_buffer =
        gl::CreateBuffer(capacity * 4 * sizeof(float), nullptr, GL_DYNAMIC_STORAGE_BIT);
    f.VertexArrayVertexBuffer(s.actor_vao.id(), 1, s.instances.id(), 0, sizeof(Instance));
    f.VertexArrayVertexBuffer(s.floor_light_vao.id(), 0, s.instances.id(), 0, sizeof(Instance));
    f.VertexArrayVertexBuffer(s.floor_light_vao.id(), 1, s.reach_buffer.id(), 0, 4 * sizeof(float));
}

Renderer::Frame Renderer::PlanFrame(const scene::FrameScene& scene) const {
    const State& s = *state_;
    const int w = settings_.width, h = settings_.height;
    Frame frame;
    frame.look = LookOf(scene.sky);
    frame.count = static_cast<GLsizei>(s.staging.size());
    frame.solid_count = s.solid_count;
    frame.light = FitLight(scene, frame.look, frame.solid_count);
    frame.msaa = SampleCount(settings_.antialiasing) > 1;
    frame.target = frame.msaa ? s.msaa_fbo.id() : s.resolved_fbo.id();
    frame.view_proj = ViewProjection(scene.camera, w, h);
    frame.sky = {SkyInverseViewProjection(scene.camera, w, h), scene.sky};
    frame.eye = scene.camera.eye.cast<float>();
    const Eigen::Vector2f floor_center(static_cast<float>(scene.floor_center.x()),
                                       static_cast<float>(scene.floor_center.z()));
    frame.floor_box = Eigen::AlignedBox2f(floor_center.array() - scene.floor.half_size_m,
                                          floor_center.array() + scene.floor.half_size_m);
    frame.floor_light = PlanFloorLight(s.reaches, frame.floor_box);
    if (frame.count > 0) frame.drawn = DrawnRect(scene, s.reaches, frame.view_proj, w, h);
    return frame;
}

// Pass 1: the solid capsules' depth from the sun: the shadow mesh's own, tested before the
// (empty) fragment shader.
// Also sets the depth and blend state every later pass starts from.
void Renderer::DrawShadowPass(const Frame& frame) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    f.Enable(GL_DEPTH_TEST);
    f.DepthFunc(GL_LESS);
    f.DepthMask(GL_TRUE);
    f.Disable(GL_BLEND);
    const int sm = settings_.shadow_map_size;
    f.BindFramebuffer(GL_FRAMEBUFFER, s.shadow_fbo.id());
    f.Viewport(0, 0, sm, sm);
    f.ClearDepth(1.0);
    f.Clear(GL_DEPTH_BUFFER_BIT);
    if (frame.solid_count == 0) return;
    // Front faces only: the mesh is convex, so a sun ray's entry into it is a front face's
    // depth (half the fragments).
    f.FrontFace(GL_CCW);
    f.Enable(GL_CULL_FACE);
    f.CullFace(GL_BACK);
    f.UseProgram(s.shadow.id());
    Set(s.shadow, "u_view_proj", frame.light.view_proj);
    f.BindVertexArray(s.actor_vao.id());
    DrawCapsules(s.shadow_mesh, 0, frame.solid_count);
}

// Pass 1b: the floor light map, one quad per solid capsule over its floor reach, each
// multiplying what the others leave (floor_light.frag).
void Renderer::DrawFloorLight(const Frame& frame) {
    if (!frame.floor_light) return;
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const FloorLight& light = *frame.floor_light;
    f.BindFramebuffer(GL_FRAMEBUFFER, s.floor_light_fbo.id());
    f.Viewport(0, 0, light.width, light.height);
    f.Disable(GL_DEPTH_TEST);
    f.Disable(GL_CULL_FACE);
    f.ClearColor(1.f, 1.f, 1.f, 1.f);
    f.Clear(GL_COLOR_BUFFER_BIT);
    f.Enable(GL_BLEND);
    f.BlendFuncSeparate(GL_ZERO, GL_SRC_COLOR, GL_ZERO, GL_SRC_ALPHA);  // dst *= src
    f.UseProgram(s.floor_light.id());
    Set(s.floor_light, "u_map_origin", light.origin);
    Set(s.floor_light, "u_map_size",
        Eigen::Vector2f(light.width * light.texel_m, light.height * light.texel_m));
    Set(s.floor_light, "u_sun_dir", frame.look.sun_dir);
    f.BindVertexArray(s.floor_light_vao.id());
    f.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, frame.solid_count);
    f.Disable(GL_BLEND);
    f.Enable(GL_DEPTH_TEST);
}

// The lit programs' per-frame uniforms (camera, sun, shadow map, the floor's lighting and
// fade), and the shadow map and floor texture bound to units 0 and 1; sRGB encoding on.
void Renderer::SetFrameUniforms(const Frame& frame, const scene::FrameScene& scene) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const SkyLook& look = frame.look;
    const int sm = settings_.shadow_map_size;
    f.Enable(GL_FRAMEBUFFER_SRGB);
    f.BindTextureUnit(0, s.shadow_depth.id());
    std::array<const gl::Program*, 4 + kActorPassCount> lit = {
        &s.floor_lit, &s.floor_shadowed, &s.actor_deferred, &s.edge_ring_program};
    for (int pass = 0; pass < kActorPassCount; ++pass) lit[4 + pass] = &s.actor[pass];
    for (const gl::Program* p : lit) {
        Set(*p, "u_view_proj", frame.view_proj);
        Set(*p, "u_light_vp", frame.light.view_proj);
        Set(*p, "u_sun_dir", look.sun_dir);
        Set(*p, "u_sun_color", look.sun_color);
        Set(*p, "u_sky_color", look.ambient_sky);
        Set(*p, "u_ground_color", look.ambient_ground);
        Set(*p, "u_eye", frame.eye);
        Set(*p, "u_shadow_texel", 1.0f / sm);
        Set(*p, "u_shadow_bias", kShadowBiasM / (frame.light.far_m - frame.light.near_m));
        SetInt(*p, "u_shadow_map", 0);
    }
    for (const gl::Program* p : {&s.floor_lit, &s.floor_shadowed}) {
        // Lighting of a surface facing +y, as Shade() in common.glsl computes it (no specular).
        const float ndl = std::max(look.sun_dir.y(), 0.0f);
        const Vector3f ambient = look.ambient_sky;  // mix(ground, sky, n.y * 0.5 + 0.5), n.y = 1
        Set(*p, "u_floor_lit", Vector3f(ambient + look.sun_color * ndl));
        Set(*p, "u_floor_shadow", ambient);
        Set(*p, "u_horizon_color", s.image_horizon.value_or(look.horizon));
        Set(*p, "u_fade_start", scene.floor.half_size_m * 0.25f);
        Set(*p, "u_fade_end", scene.floor.half_size_m * 0.9f);
    }
    if (s.floor_texture) f.BindTextureUnit(1, s.floor_texture.id());
    if (frame.floor_light) {
        f.BindTextureUnit(4, s.floor_light_map.id());
        Set(s.floor_shadowed, "u_floor_light_origin", frame.floor_light->origin);
        Set(s.floor_shadowed, "u_floor_light_scale",
            1.0f / (kFloorLightSize * frame.floor_light->texel_m));
    }
}

// Pass 2a: brings the cached background up to this frame's camera, sky and floor placement.
// When only the camera's position changed (a following camera), the sky is the same pixels and
// the floor is not: the background keeps the sky alone and the main pass draws the floor, every
// frame, instead of the floor and the sky being drawn again. Either way the frame's pixels are
// the same, whatever this renderer drew before (the floor's are the floor quad's, drawn over a
// depth of 1; the sky's depend on its key alone).
Renderer::BackgroundUpdate Renderer::UpdateBackground(const Frame& frame,
                                                      const scene::FrameScene& scene) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    // The floor is double-sided and the sky a screen triangle: no culling for them.
    f.Disable(GL_CULL_FACE);
    const BackgroundKey key = BackgroundKeyOf(scene);
    const bool same_view = s.background_key && *s.background_key == key;
    if (same_view && s.background_has_floor) return BackgroundUpdate::kKept;
    const bool same_sky = s.background_sky && *s.background_sky == frame.sky;
    if (same_sky && !same_view && !s.background_has_floor) {
        s.background_key = key;  // the sky it holds is this frame's too
        return BackgroundUpdate::kSkyOnly;
    }
    f.BindFramebuffer(GL_FRAMEBUFFER, s.background_fbo.id());
    f.Viewport(0, 0, settings_.width, settings_.height);
    if (same_view) {
        // The camera stopped: the floor goes into the background, over its sky.
        DrawFloor(frame);
    } else {
        f.Clear(GL_DEPTH_BUFFER_BIT);
        // The sky alone when the camera only moved, everywhere; with the floor otherwise,
        // where the floor is not.
        if (!same_sky) DrawFloor(frame);
        DrawSky(frame);
    }
    s.background_key = key;
    s.background_sky = frame.sky;
    s.background_has_floor = same_view || !same_sky;
    return s.background_has_floor ? BackgroundUpdate::kRedrawn : BackgroundUpdate::kSkyOnly;
}

// The whole floor, unshadowed, depth tested and written, into the bound framebuffer: into the
// background, or over a background of the sky alone in the main target. One call for both, so
// the floor's pixels and depths are the same either way.
void Renderer::DrawFloor(const Frame& frame) {
    const State& s = *state_;
    DrawFloorQuad(s.floor_lit, s.empty_vao, CornersOf(frame.floor_box));
}

// The sky at the far plane: where nothing was drawn (after the floor), or everywhere over a
// cleared depth (the background of the sky alone). Leaves depth state as found.
void Renderer::DrawSky(const Frame& frame) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const SkyLook& look = frame.look;
    f.DepthFunc(GL_LEQUAL);
    f.DepthMask(GL_FALSE);
    f.UseProgram(s.sky.id());
    Set(s.sky, "u_inv_view_proj", frame.sky.inverse_view_projection);
    Set(s.sky, "u_sun_dir", look.sun_dir);
    Set(s.sky, "u_zenith_color", look.zenith);
    Set(s.sky, "u_horizon_color", look.horizon);
    Set(s.sky, "u_ground_color", look.ground);
    Set(s.sky, "u_sun_disc_color", look.sun_disc);
    SetInt(s.sky, "u_sky_panorama", 2);
    SetInt(s.sky, "u_sky_cube", 3);
    if (s.sky_panorama) f.BindTextureUnit(2, s.sky_panorama.id());
    if (s.sky_cube) f.BindTextureUnit(3, s.sky_cube.id());
    f.BindVertexArray(s.empty_vao.id());
    f.DrawArrays(GL_TRIANGLES, 0, 3);
    f.DepthMask(GL_TRUE);
    f.DepthFunc(GL_LESS);
}

// Pass 2b: only the pixels this frame draws over, plus those the previous frame drew over,
// differ from the background: sets frame->dirty to that rectangle (the whole frame after a
// background change) and copies the background there; outside it the targets already hold
// the background (the previous frame left it there). Over a background of the sky alone, draws
// the whole floor. Then scissors the main target to this frame's drawn rectangle, so that
// whatever frames came before, every pixel outside it is the background's and the frame is
// the same as one drawn alone.
void Renderer::BeginMainPass(BackgroundUpdate background, Frame* frame) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    const int w = settings_.width, h = settings_.height;
    const PixelRect full{0, 0, w, h};
    // last_footprint_ is still the previous frame's here (Draw sets it when this one is done).
    frame->dirty = background != BackgroundUpdate::kKept || !last_footprint_
                       ? full
                       : Union(frame->drawn, last_footprint_->drawn);
    const PixelRect& dirty = frame->dirty;
    // Colour and depth both: the floor's depth then stands for the decal's (a same-format copy
    // is a plain memory copy; a scissored clear would be a drawn quad). Without multisampling
    // the stencil too, which the background never writes: the covered pixels' stencil starts
    // at 0 inside the drawn rectangle (within the dirty one) without a clear.
    if (!dirty.empty()) {
        const GLbitfield depth_stencil =
            frame->msaa ? GL_DEPTH_BUFFER_BIT : GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT;
        CopyRect(s.background_fbo.id(), frame->target, dirty, GL_COLOR_BUFFER_BIT | depth_stencil);
    }
    f.BindFramebuffer(GL_FRAMEBUFFER, frame->target);
    f.Viewport(0, 0, w, h);
    if (background == BackgroundUpdate::kSkyOnly) DrawFloor(*frame);
    f.Enable(GL_SCISSOR_TEST);
    const PixelRect& drawn = frame->drawn;
    f.Scissor(drawn.x0, drawn.y0, drawn.width(), drawn.height());
}

// Pass 2c: the floor the casters reach, lit by the floor light map, over the floor's own depth from
// the background (nothing is below the floor).
void Renderer::DrawShadowedFloor(const Frame& frame) {
    if (!frame.floor_light) return;
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    f.DepthFunc(GL_ALWAYS);
    f.DepthMask(GL_FALSE);
    DrawFloorQuad(s.floor_shadowed, s.empty_vao, CornersOf(frame.floor_light->reach));
    f.DepthMask(GL_TRUE);
    f.DepthFunc(GL_LESS);
}

// Pass 2d: the capsules, solid then ghosts, ray-traced in actor.frag on the actor mesh.
void Renderer::DrawActors(const Frame& frame, const scene::FrameScene& scene) {
    if (frame.count == 0) return;
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    // The y flip mirrors the image, so front faces wind clockwise on screen.
    f.FrontFace(GL_CW);
    f.Enable(GL_CULL_FACE);
    f.CullFace(GL_BACK);
    f.BindVertexArray(s.actor_vao.id());
    // Without multisampling actor.frag keeps the pixels the exact capsule covers; analytic
    // edges also widen the mesh by a pixel and ramp the coverage over one pixel.
    const bool analytic = settings_.antialiasing == Antialiasing::kAnalytic;
    const double pixel_per_m =
        analytic ? 2.0 * std::tan(scene.camera.fov_y_deg * math::kPi / 360.0) / settings_.height
                 : 0.0;
    const Vector3f forward = ViewForward(scene.camera);
    std::array<const gl::Program*, 1 + kActorPassCount> actor_programs = {&s.edge_ring_program};
    for (int pass = 0; pass < kActorPassCount; ++pass) actor_programs[1 + pass] = &s.actor[pass];
    for (const gl::Program* p : actor_programs) {
        Set(*p, "u_pixel_per_m", static_cast<float>(pixel_per_m));
        Set(*p, "u_view_forward", forward);
    }
    // Only the edge ring takes rays from pixels.
    if (analytic) {
        Set(s.edge_ring_program, "u_pixel_ray",
            PixelRayMatrix(scene.camera, settings_.width, settings_.height));
    }
    Set(s.actor_deferred, "u_inv_view_proj", Matrix4f(frame.view_proj.inverse()));
    if (frame.solid_count > 0) DrawSolidActors(frame, analytic);
    if (frame.count > frame.solid_count) DrawGhosts(frame);
}

// The solid capsules. With multisampling, every sample in one shaded pass. Otherwise the
// fully covered pixels' depth, then their shading where that depth won (each visible pixel
// shaded once), then with analytic antialiasing the partly covered ones blended over what is
// there, depth tested (an interior drawn above has the same depth and fails) but not written,
// so every edge that reaches a pixel blends into it.
void Renderer::DrawSolidActors(const Frame& frame, bool analytic) {
    const State& s = *state_;
    const gl::Functions& f = gl::fn();
    const GLsizei n = frame.solid_count;
    if (frame.msaa) {
        DrawCapsulesWith(s.actor[kAllSamples], s.actor_mesh, 0, n);
        return EndPass("multisampled");
    }
    // The covered pixels: each one's winner, by the true surfaces' depth, into the main depth
    // (over the background's), and stencil 1 (over the 0 that BeginMainPass copied from it).
    f.BindFramebuffer(GL_FRAMEBUFFER, s.winner_fbo.id());
    // Where no capsule wins the target says so (the edge ring reads it; the deferred shading only
    // reads the pixels the stencil marks): over the drawn rectangle, a memory copy.
    if (analytic) {
        const PixelRect& drawn = frame.drawn;
        f.CopyImageSubData(s.no_winner.id(), GL_TEXTURE_2D, 0, drawn.x0, drawn.y0, 0,
                           s.winner_id.id(), GL_TEXTURE_2D, 0, drawn.x0, drawn.y0, 0, drawn.width(),
                           drawn.height(), 1);
    }
    f.Enable(GL_STENCIL_TEST);
    f.StencilFunc(GL_ALWAYS, 1, 0xFF);
    f.StencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    DrawCapsulesWith(s.actor[kWinner], s.actor_mesh, 0, n);
    EndPass("winner");
    // Their shading, once per covered pixel, where the stencil says (tested before it runs).
    f.BindFramebuffer(GL_FRAMEBUFFER, frame.target);
    f.Enable(GL_STENCIL_TEST);
    f.StencilFunc(GL_EQUAL, 1, 0xFF);
    f.StencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    f.Disable(GL_DEPTH_TEST);
    f.Disable(GL_CULL_FACE);
    f.UseProgram(s.actor_deferred.id());
    f.BindTextureUnit(5, s.winner_id.id());
    f.BindTextureUnit(7, s.instance_texels.id());
    f.BindVertexArray(s.empty_vao.id());
    f.DrawArrays(GL_TRIANGLES, 0, 3);
    EndPass("deferred");
    f.Disable(GL_STENCIL_TEST);
    f.Enable(GL_DEPTH_TEST);
    f.Enable(GL_CULL_FACE);
    f.BindVertexArray(s.actor_vao.id());
    if (!analytic) return;
    // The edges read the depth they are tested against (writing none): the winner pass's
    // writes must be visible to their texture fetches.
    f.TextureBarrier();
    f.BindTextureUnit(6, s.msaa_depth.id());
    SetBlending(true, GL_LESS);
    // The ring has no winding of its own to keep.
    f.Disable(GL_CULL_FACE);
    DrawRunsWith(s.edge_ring_program, s.edge_ring, s.ring_runs);
    f.Enable(GL_CULL_FACE);
    DrawRunsWith(s.actor[kEdges], s.actor_mesh, s.mesh_edge_runs);
    SetBlending(false, GL_LESS);
    EndPass("edges");
}

// Ghosts (the translucent capsules): their depth first, then their colour blended where they
// are nearest, so a ghost is one translucent layer (its own bones do not show through each
// other).
void Renderer::DrawGhosts(const Frame& frame) {
    const State& s = *state_;
    const gl::Functions& f = gl::fn();
    const GLsizei ghosts = frame.count - frame.solid_count;
    const gl::Program& depth = s.actor[frame.msaa ? kAllSamples : kGhostDepth];
    const gl::Program& colour = s.actor[frame.msaa ? kAllSamples : kGhostColour];
    f.ColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    DrawCapsulesWith(depth, s.ghost_mesh, frame.solid_count, ghosts);
    f.ColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    SetBlending(true, GL_LEQUAL);
    DrawCapsulesWith(colour, s.ghost_mesh, frame.solid_count, ghosts);
    SetBlending(false, GL_LESS);
    EndPass("ghosts");
}

void Renderer::EndPass(const char* name) {
    if (!settings_.profile_passes) return;
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    f.Finish();
    const double cpu_s = core::ThreadCpuSeconds() - pass_start_cpu_s_;
    GLuint64 fragments = 0;
    if (s.fragment_query) {
        f.EndQuery(GL_FRAGMENT_SHADER_INVOCATIONS);
        f.GetQueryObjectui64v(s.fragment_query.id(), GL_QUERY_RESULT, &fragments);
    }
    if (name) {
        auto it = std::find_if(pass_costs_.begin(), pass_costs_.end(),
                               [&](const PassCost& p) { return p.name == name; });
        if (it == pass_costs_.end()) it = pass_costs_.insert(it, PassCost{name});
        it->cpu_s += cpu_s;
        it->fragments += static_cast<double>(fragments);
    } else {
        ++profiled_frames_;
    }
    if (s.fragment_query) f.BeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS, s.fragment_query.id());
    pass_start_cpu_s_ = core::ThreadCpuSeconds();
}

// Pass 3: ends the main pass (scissor off, counter-clockwise front faces again) and, with
// multisampling, resolves the dirty rectangle into the resolved target (readback follows in
// Render / RenderLinear).
void Renderer::Resolve(const Frame& frame) {
    State& s = *state_;
    const gl::Functions& f = gl::fn();
    f.Disable(GL_SCISSOR_TEST);
    f.FrontFace(GL_CCW);
    const PixelRect& dirty = frame.dirty;
    if (!frame.msaa || dirty.empty()) return;
    CopyRect(s.msaa_fbo.id(), s.resolved_fbo.id(), dirty, GL_COLOR_BUFFER_BIT);
}

}  // namespace mocap::render
