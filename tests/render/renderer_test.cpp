// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The renderer in process (OSMesa): which settings it accepts, what each antialiasing mode
// draws, measured against exact coverage ray cast on the CPU and against the renderer's own 4x4
// supersampling, and which surface of a capsule is seen.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/srgb.h"
#include "gl/context.h"
#include "render/shader_library.h"

namespace mocap::render {
namespace {

constexpr int kWidth = 320, kHeight = 180;

std::string ValidateError(const RenderSettings& settings) {
    auto ok = settings.Validate();
    return ok ? std::string("(valid)") : ok.error().message();
}

// Each setting out of range, one at a time; the message names it in RenderSettings' terms.
TEST(RenderSettings, ValidateRejectsEachSettingOutOfRange) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    {
        RenderSettings s;
        s.width = 9000;
        EXPECT_EQ(ValidateError(s), "width 9000 is outside 16..8192 pixels");
    }
    {
        RenderSettings s;
        s.height = 15;
        EXPECT_EQ(ValidateError(s), "height 15 is outside 16..8192 pixels");
    }
    {
        RenderSettings s;
        s.shadow_map_size = 20;
        EXPECT_EQ(ValidateError(s), "shadow map size 20 is outside 64..8192 texels");
    }
    {
        RenderSettings s;
        s.shadow_map_size = kMaxShadowMap + 1;
        EXPECT_EQ(ValidateError(s), "shadow map size 8193 is outside 64..8192 texels");
    }
    for (const float tile : {0.0f, -1.0f, nan, inf}) {
        RenderSettings s;
        s.floor_tile_m = tile;
        EXPECT_NE(ValidateError(s).find("floor tile size"), std::string::npos) << tile;
    }
    {
        RenderSettings s;
        s.floor_color_a = {1.5f, 0.5f, 0.5f};
        EXPECT_EQ(ValidateError(s), "floor colour a (1.5, 0.5, 0.5) is outside 0..1");
    }
    {
        RenderSettings s;
        s.floor_color_b = {0.5f, nan, 0.5f};
        EXPECT_EQ(ValidateError(s), "floor colour b (0.5, nan, 0.5) is outside 0..1");
    }
    {
        RenderSettings s;
        s.floor_color_b = {0.5f, 0.5f, -0.01f};
        EXPECT_EQ(ValidateError(s), "floor colour b (0.5, 0.5, -0.01) is outside 0..1");
    }
}

TEST(RenderSettings, TheDefaultsAndTheBoundsAreValid) {
    EXPECT_TRUE(RenderSettings().Validate());
    RenderSettings s;
    s.width = kMinImageSize;
    s.height = kMaxImageSize;
    s.shadow_map_size = kMinShadowMap;
    s.floor_color_a = {0.0f, 0.0f, 0.0f};
    s.floor_color_b = {1.0f, 1.0f, 1.0f};
    EXPECT_TRUE(s.Validate());
    s.shadow_map_size = kMaxShadowMap;
    EXPECT_TRUE(s.Validate());
}

// Limbs at several angles and radii (the thinnest about 2 pixels across), a sphere, crossings
// and a limb in front of another: the edges antialiasing has to get right.
scene::FrameScene Limbs() {
    scene::FrameScene s;
    const Eigen::Vector3f skin(0.85f, 0.36f, 0.20f), blue(0.20f, 0.30f, 0.80f);
    s.capsules.push_back({{0.0f, 0.3f, 0.0f}, {0.1f, 1.5f, 0.0f}, 0.09f, skin, 0.35f});
    s.capsules.push_back({{-0.7f, 1.2f, 0.2f}, {0.7f, 0.9f, -0.2f}, 0.05f, blue, 0.35f});
    s.capsules.push_back({{-0.6f, 0.2f, 0.4f}, {0.5f, 1.6f, 0.4f}, 0.012f, skin, 0.35f});
    s.capsules.push_back({{0.45f, 0.6f, 0.3f}, {0.45f, 0.6f, 0.3f}, 0.14f, blue, 0.35f});
    s.capsules.push_back({{-0.3f, 0.1f, 0.6f}, {-0.9f, 0.5f, 0.1f}, 0.035f, skin, 0.35f});
    s.camera.eye = {0.4, 1.1, 3.2};
    s.camera.target = {0.0, 0.85, 0.0};
    return s;
}

class RendererTest : public ::testing::Test {
  protected:
    void SetUp() override {
        auto context = gl::Context::Create({gl::Backend::kOsMesa, 4, 5});
        ASSERT_TRUE(context) << context.error().ToString();
        context_ = std::move(*context);
    }

    static RenderSettings Settings(Antialiasing aa, int width = kWidth, int height = kHeight) {
        RenderSettings settings;
        settings.width = width;
        settings.height = height;
        settings.antialiasing = aa;
        return settings;
    }

    core::Image Render(const scene::FrameScene& scene, Antialiasing aa, int width = kWidth,
                       int height = kHeight) {
        auto renderer = Renderer::Create(Settings(aa, width, height));
        EXPECT_TRUE(renderer) << renderer.error().ToString();
        core::Image image;
        if (!renderer) return image;
        auto ok = (*renderer)->Render(scene, &image);
        EXPECT_TRUE(ok) << ok.error().ToString();
        return image;
    }

    std::unique_ptr<gl::Context> context_;
};

// Create reports Validate's error as a usage error, before touching the GL.
TEST_F(RendererTest, CreateRejectsInvalidSettings) {
    RenderSettings settings;
    settings.width = 9000;
    auto renderer = Renderer::Create(settings);
    ASSERT_FALSE(renderer);
    EXPECT_EQ(renderer.error().kind(), core::ErrorKind::kUsage);
    EXPECT_EQ(renderer.error().message(), "width 9000 is outside 16..8192 pixels");
}

// Pixel (x, y) of an RGBA8 image, rows top-down.
const std::uint8_t* Pixel(const core::Image& image, int x, int y) {
    return image.view().row(y) + static_cast<std::size_t>(x) * 4;
}

// The mean of each `factor` x `factor` block in linear light, as sRGB values in 0..1 (RGB only).
std::vector<double> Downsample(const core::Image& big, int factor) {
    const int w = big.width() / factor, h = big.height() / factor;
    std::vector<double> out(static_cast<std::size_t>(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 3; ++c) {
                double sum = 0;
                for (int dy = 0; dy < factor; ++dy) {
                    for (int dx = 0; dx < factor; ++dx) {
                        sum += core::SrgbToLinear(Pixel(big, x * factor + dx, y * factor + dy)[c] /
                                                  255.0);
                    }
                }
                out[(static_cast<std::size_t>(y) * w + x) * 3 + c] =
                    core::LinearToSrgb(sum / (factor * factor));
            }
        }
    }
    return out;
}

// PSNR (dB, peak 1) of `image` against `reference` over the pixels where the reference differs
// from `background` (the capsules, their shadows and a pixel around), where antialiasing acts.
double PsnrOverActors(const core::Image& image, const std::vector<double>& reference,
                      const core::Image& background) {
    double sum = 0;
    int n = 0;
    for (int y = 1; y + 1 < kHeight; ++y) {
        for (int x = 1; x + 1 < kWidth; ++x) {
            bool near_actor = false;
            for (int dy = -1; dy <= 1 && !near_actor; ++dy) {
                for (int dx = -1; dx <= 1 && !near_actor; ++dx) {
                    for (int c = 0; c < 3; ++c) {
                        if (Pixel(image, x + dx, y + dy)[c] != Pixel(background, x + dx, y + dy)[c])
                            near_actor = true;
                    }
                }
            }
            if (!near_actor) continue;
            for (int c = 0; c < 3; ++c) {
                const double d = Pixel(image, x, y)[c] / 255.0 -
                                 reference[(static_cast<std::size_t>(y) * kWidth + x) * 3 + c];
                sum += d * d;
                ++n;
            }
        }
    }
    EXPECT_GT(n, 3000);  // the capsules are on screen
    return 10 * std::log10(1.0 / (sum / n));
}

// Analytic coverage is at least as close to the renderer's own 4x4 supersampling as 4x
// multisampling, and far closer than one sample per pixel: shaded capsules, their shadows and
// the floor. A bug the supersampled render shares (projection, coverage, edge width) does not
// show here; AnalyticCoverageMatchesRayCastingBetterThanMsaa4 below measures coverage against
// a reference independent of the renderer.
TEST_F(RendererTest, AnalyticEdgesMatchSupersamplingAsWellAsMsaa4) {
    const scene::FrameScene scene = Limbs();
    const std::vector<double> reference =
        Downsample(Render(scene, Antialiasing::kNone, kWidth * 4, kHeight * 4), 4);
    scene::FrameScene empty = scene;
    empty.capsules.clear();
    const core::Image background = Render(empty, Antialiasing::kNone);
    const double analytic =
        PsnrOverActors(Render(scene, Antialiasing::kAnalytic), reference, background);
    const double msaa4 = PsnrOverActors(Render(scene, Antialiasing::kMsaa4), reference, background);
    const double none = PsnrOverActors(Render(scene, Antialiasing::kNone), reference, background);
    std::printf("PSNR against 4x4 supersampling: analytic %.1f dB, msaa4 %.1f dB, none %.1f dB\n",
                analytic, msaa4, none);
    EXPECT_GE(analytic, msaa4 - 0.5);
    EXPECT_GE(analytic, none + 6.0);
}

// An antialiasing reference independent of the renderer: each pixel's exact coverage of the
// capsules by ray casting on the CPU, against the coverage a render shows of black capsules
// over the sky.

// The pinhole of scene::Camera (camera.h: eye, target, up, vertical field of view; aspect =
// width / height), re-derived here rather than taken from Camera::View or Projection. Image
// points are in pixels: x from the left edge, y down from the top edge (row 0 is the top row,
// as Render returns it); pixel (x, y) spans [x, x + 1] x [y, y + 1], its centre at + 0.5.
// AnalyticCoverageMatchesRayCastingBetterThanMsaa4 checks these against the renders: a tenth
// of a pixel off, or the rows flipped, fails it.
struct ReferenceCamera {
    ReferenceCamera(const scene::Camera& camera, int w, int h)
        : eye(camera.eye), width(w), height(h) {
        forward = (camera.target - camera.eye).normalized();
        const double tan_y = std::tan(math::DegToRad(camera.fov_y_deg / 2));
        const Eigen::Vector3d side = forward.cross(camera.up).normalized();
        right = side * tan_y * width / height;
        up = side.cross(forward) * tan_y;
        pixel_angle = 2 * tan_y / height;
    }
    // The unit ray from the eye through image point (px, py).
    Eigen::Vector3d Ray(double px, double py) const {
        return (forward + (2 * px / width - 1) * right + (1 - 2 * py / height) * up).normalized();
    }

    Eigen::Vector3d eye, forward, right, up;  // right and up: the image's half-extents at depth 1
    int width, height;
    double pixel_angle;  // a pixel's side at depth 1 on the axis: no pixel subtends more (radians)
};

// The least distance between the ray origin + t * dir (t >= 0, dir unit) and the segment
// a + s (b - a), 0 <= s <= 1: the minimum of a convex quadratic in (t, s) over that domain,
// either inside it (the common perpendicular) or on its boundary (an end against the ray, or
// the origin against the segment).
double RaySegmentDistance(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                          const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d axis = b - a, w = origin - a;
    const double along = dir.dot(axis), len2 = axis.squaredNorm();
    const double denom = len2 - along * along;  // len2 sin^2(angle between ray and axis)
    if (denom > 1e-12 * len2) {
        const double s = (axis.dot(w) - along * dir.dot(w)) / denom;
        const double t = s * along - dir.dot(w);
        if (s >= 0 && s <= 1 && t >= 0) return (w + t * dir - s * axis).norm();
    }
    const auto point_to_ray = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d from = origin - p;
        return (from + std::max(0.0, -dir.dot(from)) * dir).norm();
    };
    const double s0 = len2 > 0 ? std::clamp(axis.dot(w) / len2, 0.0, 1.0) : 0.0;
    return std::min({point_to_ray(a), point_to_ray(b), (w - s0 * axis).norm()});
}

// Per pixel coverage in 0..1, rows top-down.
struct CoverageMap {
    int width = 0, height = 0;
    std::vector<double> c;
    double at(int x, int y) const { return c[static_cast<std::size_t>(y) * width + x]; }
};

// The reference: coverage by the union of the capsules, and where one capsule alone covers a
// pixel whole (analytic coverage combines two partial ones as if independent,
// 1 - (1 - a)(1 - b), so a pixel only their union covers whole is not held to 1).
struct ReferenceCoverage {
    CoverageMap coverage;
    std::vector<bool> whole;  // one capsule covers the pixel
    bool WholeAt(int x, int y) const {
        return whole[static_cast<std::size_t>(y) * coverage.width + x];
    }
};

// Ray casts `n` x `n` stratified subsamples per pixel (each jittered in its cell, fixed seed).
// A pixel whose centre ray passes farther than `margin` from a capsule's surface is wholly in
// or out of it without sampling: another ray through the pixel is within pixel_angle of the
// centre ray, which moves its distance to the segment by at most that times the segment's
// farthest end from the eye (the margin allows 1.5 times that).
ReferenceCoverage CastCoverage(const scene::FrameScene& scene, int width, int height, int n) {
    const ReferenceCamera camera(scene.camera, width, height);
    struct Limb {
        Eigen::Vector3d a, b;
        double radius, margin;
    };
    std::vector<Limb> limbs;
    for (const scene::Capsule& c : scene.capsules) {
        const Eigen::Vector3d a = c.start.cast<double>(), b = c.end.cast<double>();
        const double far = std::max((a - camera.eye).norm(), (b - camera.eye).norm());
        limbs.push_back({a, b, c.radius, 1.5 * camera.pixel_angle * far});
    }
    std::mt19937 rng(19);
    const auto jitter = [&rng] { return (rng() >> 8) * (1.0 / (1 << 24)); };
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    ReferenceCoverage ref{{width, height, std::vector<double>(pixels)}, std::vector<bool>(pixels)};
    std::vector<const Limb*> near;
    std::vector<int> hits;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t pixel = static_cast<std::size_t>(y) * width + x;
            const Eigen::Vector3d centre = camera.Ray(x + 0.5, y + 0.5);
            bool inside = false;
            near.clear();
            for (const Limb& limb : limbs) {
                const double gap = RaySegmentDistance(camera.eye, centre, limb.a, limb.b);
                inside = inside || gap < limb.radius - limb.margin;
                if (std::abs(gap - limb.radius) <= limb.margin) near.push_back(&limb);
            }
            if (inside || near.empty()) {
                ref.coverage.c[pixel] = ref.whole[pixel] = inside;
                continue;
            }
            hits.assign(near.size(), 0);
            int union_hits = 0;
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    const Eigen::Vector3d ray =
                        camera.Ray(x + (i + jitter()) / n, y + (j + jitter()) / n);
                    bool hit = false;
                    for (std::size_t k = 0; k < near.size(); ++k) {
                        // The eye is outside every capsule: the ray meets it where it passes
                        // within the radius of the segment.
                        if (RaySegmentDistance(camera.eye, ray, near[k]->a, near[k]->b) <=
                            near[k]->radius) {
                            ++hits[k];
                            hit = true;
                        }
                    }
                    union_hits += hit;
                }
            }
            ref.coverage.c[pixel] = static_cast<double>(union_hits) / (n * n);
            ref.whole[pixel] = *std::max_element(hits.begin(), hits.end()) == n * n;
        }
    }
    return ref;
}

// The coverage a render shows of black capsules over `background` (the same scene without
// them): in linear light a pixel is (1 - c) B, so c = 1 - I / B, in B's brightest channel.
CoverageMap MeasuredCoverage(const core::Image& image, const core::Image& background) {
    CoverageMap map{image.width(), image.height(),
                    std::vector<double>(static_cast<std::size_t>(image.width()) * image.height())};
    for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
            const std::uint8_t* b = Pixel(background, x, y);
            const int channel = static_cast<int>(std::max_element(b, b + 3) - b);
            const double lb = core::SrgbToLinear(b[channel] / 255.0);
            const double li = core::SrgbToLinear(Pixel(image, x, y)[channel] / 255.0);
            map.c[static_cast<std::size_t>(y) * map.width + x] = lb > 0 ? 1 - li / lb : 0;
        }
    }
    return map;
}

// Limbs() raised by a metre and painted black (albedo 0 and specular 0: Shade in common.glsl
// is then exactly 0, as it has no term besides albedo x light and specular x light), with a
// limb 1.3 pixels across added in front of the sphere (Limbs()' thinnest is 2.3 here); seen
// from below the lowest of them, looking up, so that only sky is behind them.
scene::FrameScene BlackLimbsAgainstSky() {
    scene::FrameScene s = Limbs();
    s.capsules.push_back({{0.05f, 0.25f, 0.9f}, {0.75f, 1.0f, 0.6f}, 0.006f, {}, 0.0f});
    for (scene::Capsule& c : s.capsules) {
        c.start.y() += 1.0f;
        c.end.y() += 1.0f;
        c.color.setZero();
        c.specular = 0.0f;
    }
    s.camera.eye = {0.4, 1.0, 3.2};
    s.camera.target = {0.0, 1.85, 0.0};
    return s;
}

// How a mode's coverage differs from the reference, over the pixels that see only sky behind
// the capsules (rays above the horizon; the floor and the shadows on it are below).
struct CoverageError {
    int edges = 0;                       // pixels partly covered in the reference, or next to one
    double edge_mean = 0, edge_p95 = 0;  // |error| over them
    double area = 0;         // sum of the signed errors / sum of the reference's coverage
    double outside_max = 0;  // most coverage where the reference has none
    double inside_max = 0;   // most coverage missing where one capsule covers the pixel whole
};

CoverageError CompareCoverage(const CoverageMap& measured, const ReferenceCoverage& reference,
                              const scene::Camera& camera) {
    const CoverageMap& ref = reference.coverage;
    const ReferenceCamera ref_camera(camera, ref.width, ref.height);
    const auto partial = [&](int x, int y) { return ref.at(x, y) > 0 && ref.at(x, y) < 1; };
    CoverageError e;
    std::vector<double> edge_errors;
    double signed_sum = 0, covered = 0;
    for (int y = 1; y + 1 < ref.height; ++y) {
        for (int x = 1; x + 1 < ref.width; ++x) {
            if (ref_camera.Ray(x + 0.5, y + 1).y() < 0.01) continue;  // near or below the horizon
            const double c = ref.at(x, y), d = measured.at(x, y) - c;
            signed_sum += d;
            covered += c;
            bool edge = false;
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) edge = edge || partial(x + dx, y + dy);
            }
            if (edge) edge_errors.push_back(std::abs(d));
            if (c == 0) e.outside_max = std::max(e.outside_max, d);
            if (reference.WholeAt(x, y)) e.inside_max = std::max(e.inside_max, -d);
        }
    }
    e.edges = static_cast<int>(edge_errors.size());
    if (edge_errors.empty()) return e;
    for (double d : edge_errors) e.edge_mean += d / e.edges;
    std::sort(edge_errors.begin(), edge_errors.end());
    e.edge_p95 = edge_errors[edge_errors.size() * 95 / 100];
    e.area = signed_sum / covered;
    return e;
}

// Each mode's coverage of black capsules against CastCoverage's (16 x 16 subsamples per
// pixel), in 8-bit sRGB renders, where one step of this sky is about 0.012 of coverage.
// Measured here (llvmpipe, 320 x 180, 3540 edge pixels), |error| over the edge pixels:
//   analytic: mean 0.0072, p95 0.039; area +0.07%; outside and inside 0 exactly
//   msaa4:    mean 0.031,  p95 0.166; area -1.0%; outside 0, inside up to 0.25 (one sample:
//             its mesh is inscribed in the capsule, so up to 2% of the radius thin)
//   none:     mean 0.072,  p95 0.406; area +0.00%; outside and inside 0
// The analytic bounds fail with every capsule drawn 1% thicker (mean 0.017, p95 0.082, area
// +1.2%, outside 0.058) or thinner (area -1.0%, inside 0.060), or the reference camera moved
// by a tenth of a pixel across or down (mean 0.020, p95 0.10, outside 0.03..0.10).
TEST_F(RendererTest, AnalyticCoverageMatchesRayCastingBetterThanMsaa4) {
    const scene::FrameScene scene = BlackLimbsAgainstSky();
    const ReferenceCoverage reference = CastCoverage(scene, kWidth, kHeight, 16);
    scene::FrameScene empty = scene;
    empty.capsules.clear();
    const core::Image background = Render(empty, Antialiasing::kNone);
    std::map<Antialiasing, CoverageError> errors;
    for (Antialiasing aa : {Antialiasing::kAnalytic, Antialiasing::kMsaa4, Antialiasing::kNone}) {
        const CoverageError& e = errors[aa] = CompareCoverage(
            MeasuredCoverage(Render(scene, aa), background), reference, scene.camera);
        std::printf(
            "coverage error of mode %d over %d edge pixels: mean %.4f, p95 %.4f; area %+.4f; "
            "outside %.4f, inside %.4f\n",
            static_cast<int>(aa), e.edges, e.edge_mean, e.edge_p95, e.area, e.outside_max,
            e.inside_max);
        EXPECT_GT(e.edges, 3000);  // the capsules are on screen, in front of the sky
        // No mode covers a pixel the capsules miss (one 8-bit step allowed).
        EXPECT_LE(e.outside_max, 0.015) << "mode " << static_cast<int>(aa);
    }
    const CoverageError& analytic = errors[Antialiasing::kAnalytic];
    const CoverageError& msaa4 = errors[Antialiasing::kMsaa4];
    const CoverageError& none = errors[Antialiasing::kNone];
    EXPECT_LE(analytic.edge_mean, 0.011);               // 0.0072
    EXPECT_LE(analytic.edge_p95, 0.06);                 // 0.039
    EXPECT_LE(std::abs(analytic.area), 0.004);          // 0.0007
    EXPECT_LE(analytic.inside_max, 0.015);              // 0
    EXPECT_LE(none.inside_max, 0.015);                  // 0
    EXPECT_LE(analytic.edge_mean, msaa4.edge_mean);     // 4.3 times lower
    EXPECT_LE(analytic.edge_p95, msaa4.edge_p95);       // 4.2 times
    EXPECT_LE(analytic.edge_mean, none.edge_mean / 4);  // 10 times
    EXPECT_LE(analytic.edge_p95, none.edge_p95 / 4);    // 10 times
}

// A capsule inside a larger sphere is hidden by it: the renderer draws each capsule's near
// side (an inverted winding would show far sides, and the inner capsule through the sphere).
TEST_F(RendererTest, ACapsuleInsideASphereIsHidden) {
    scene::FrameScene scene;
    const Eigen::Vector3f red(0.9f, 0.05f, 0.05f), green(0.05f, 0.9f, 0.05f);
    scene.capsules.push_back({{0.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 0.5f, red, 0.0f});
    scene.capsules.push_back({{-0.1f, 0.9f, 0.0f}, {0.1f, 1.1f, 0.0f}, 0.2f, green, 0.0f});
    scene.camera.eye = {0.0, 1.0, 3.0};
    scene.camera.target = {0.0, 1.0, 0.0};
    for (Antialiasing aa : {Antialiasing::kAnalytic, Antialiasing::kMsaa4, Antialiasing::kNone}) {
        const core::Image image = Render(scene, aa);
        const std::uint8_t* centre = Pixel(image, kWidth / 2, kHeight / 2);
        EXPECT_GT(centre[0], 2 * centre[1]) << "mode " << static_cast<int>(aa);
    }
}

// The checker's colours come from the settings: a red floor renders red.
TEST_F(RendererTest, TheFloorTakesItsColoursFromTheSettings) {
    scene::FrameScene scene = Limbs();
    scene.capsules.clear();
    RenderSettings settings;
    settings.width = kWidth;
    settings.height = kHeight;
    settings.floor_color_a = settings.floor_color_b = {0.8f, 0.05f, 0.05f};
    auto renderer = Renderer::Create(settings);
    ASSERT_TRUE(renderer) << renderer.error().ToString();
    core::Image red;
    ASSERT_TRUE((*renderer)->Render(scene, &red));
    const core::Image grey = Render(scene, Antialiasing::kAnalytic);
    const std::uint8_t* r = Pixel(red, kWidth / 2, kHeight - 4);  // the floor near the camera
    const std::uint8_t* g = Pixel(grey, kWidth / 2, kHeight - 4);
    EXPECT_GT(r[0], 2 * r[1]);
    EXPECT_LT(std::abs(int{g[0]} - int{g[1]}), 8);  // the default checker is grey
}

// The fragments the "background" pass ran for one frame drawn by `renderer` after what it drew
// before (profile_passes), and the frame.
double BackgroundFragments(Renderer* renderer, const scene::FrameScene& scene, core::Image* image) {
    renderer->ClearPassCosts();
    EXPECT_TRUE(renderer->Render(scene, image));
    for (const PassCost& pass : renderer->pass_costs()) {
        if (pass.name == "background") return pass.fragments;
    }
    ADD_FAILURE() << "no background pass";
    return 0;
}

// A camera that moves without turning (a following camera, the floor square under its target)
// keeps the cached sky: the frame draws the floor alone, and is the same bytes as the frame drawn
// by a fresh renderer, through every change of the cache (moved, moved again, stopped, moved,
// turned), in each antialiasing mode.
TEST_F(RendererTest, ACameraThatMovesWithoutTurningKeepsTheSkyAndTheSameFrames) {
    for (Antialiasing aa : {Antialiasing::kAnalytic, Antialiasing::kMsaa4, Antialiasing::kNone}) {
        RenderSettings settings = Settings(aa);
        settings.profile_passes = true;
        auto renderer = Renderer::Create(settings);
        ASSERT_TRUE(renderer) << renderer.error().ToString();
        scene::FrameScene scene = Limbs();
        // Steps that change the last bits of the camera's direction, as a following camera's do.
        const math::Vec3 step(0.25, 0.0, -0.125);
        std::vector<double> fragments;
        for (int frame = 0; frame < 6; ++frame) {
            if (frame == 1 || frame == 2 || frame == 4) {  // moved; 3 stopped; 5 turned
                scene.camera.eye += step;
                scene.camera.target += step;
                for (scene::Capsule& c : scene.capsules) {
                    c.start += step.cast<float>();
                    c.end += step.cast<float>();
                }
            } else if (frame == 5) {
                scene.camera.target.x() += 0.3;
            }
            scene.floor_center = scene.camera.target;
            core::Image image;
            fragments.push_back(BackgroundFragments(renderer->get(), scene, &image));
            const core::Image alone = Render(scene, aa);
            ASSERT_EQ(image.size_bytes(), alone.size_bytes());
            EXPECT_TRUE(std::equal(image.data(), image.data() + image.size_bytes(), alone.data()))
                << "mode " << static_cast<int>(aa) << ", frame " << frame;
        }
        // Frame 0 drew the floor, then the sky where the floor is not; frame 1 the sky everywhere
        // (the background keeps it alone) and the floor in the main pass; frame 2 the floor
        // alone; frame 3, stopped, the floor into the background; frame 4 as frame 1; frame 5,
        // turned, as frame 0. (llvmpipe counts whole blocks, so frames 0 and 1 count alike.)
        const std::string mode = "mode " + std::to_string(static_cast<int>(aa));
        EXPECT_LT(fragments[2], 0.6 * fragments[0]) << mode;
        EXPECT_LT(fragments[3], 0.6 * fragments[0]) << mode;
        EXPECT_GT(fragments[4], fragments[2]) << mode;
        EXPECT_GT(fragments[5], fragments[2]) << mode;
    }
}

// The sky is drawn from the view's rotation alone, whatever the far plane: a camera standing far
// off (a giant's stage) sees the same background as one with the default 400 m, the zenith's
// gradient included. (The sky's matrix keeps 16 significant bits an entry; its last row, 1 / far,
// does not survive that beyond 4 km, and dividing by it flattened the whole sky.)
TEST_F(RendererTest, TheSkyDoesNotDependOnTheFarPlane) {
    scene::FrameScene scene = Limbs();
    scene.capsules.clear();
    const core::Image near = Render(scene, Antialiasing::kAnalytic);
    scene.camera.far_m = 10000.0;
    const core::Image far = Render(scene, Antialiasing::kAnalytic);
    ASSERT_EQ(near.size_bytes(), far.size_bytes());
    EXPECT_TRUE(std::equal(near.data(), near.data() + near.size_bytes(), far.data()));
    // The top row is the sky's gradient, not its horizon colour.
    EXPECT_NE(Pixel(far, kWidth / 2, 0)[2], Pixel(far, kWidth / 2, kHeight / 3)[2]);
}

// A folder holding actor.vert with `from` replaced by `to` (the other shaders stay embedded), for
// RenderSettings::shader_dir; fails the test if `from` is not in it.
std::string ActorVertexShaderWith(const std::string& name, const std::string& from,
                                  const std::string& to) {
    auto source = ShaderLibrary("").Get("actor.vert");
    EXPECT_TRUE(source) << source.error().ToString();
    std::string text = source ? *source : "";
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "actor.vert") << text;
    return dir.string();
}

// Frames of `scene` at twice the test size from 24 cameras all round it (12 above, 12 below),
// rendered with analytic edges and the shaders of `shader_dir` ("": the embedded ones).
std::vector<core::Image> RenderAllRound(scene::FrameScene scene, const std::string& shader_dir) {
    RenderSettings settings;
    settings.width = 2 * kWidth;
    settings.height = 2 * kHeight;
    settings.antialiasing = Antialiasing::kAnalytic;
    settings.shader_dir = shader_dir;
    auto renderer = Renderer::Create(settings);
    EXPECT_TRUE(renderer) << renderer.error().ToString();
    std::vector<core::Image> frames(24);
    for (std::size_t i = 0; renderer && i < frames.size(); ++i) {
        const double azimuth = 2 * math::kPi * static_cast<double>(i) / 12;
        const double height = i < 12 ? 0.2 : -0.3;
        scene.camera.eye = scene.camera.target +
                           3.2 * Eigen::Vector3d(std::sin(azimuth), height, std::cos(azimuth));
        EXPECT_TRUE((*renderer)->Render(scene, &frames[i]));
    }
    return frames;
}

// How many of two frame lists' frames differ in any byte.
int DifferingFrames(const std::vector<core::Image>& a, const std::vector<core::Image>& b) {
    int count = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        count += !std::equal(a[i].data(), a[i].data() + a[i].size_bytes(), b[i].data());
    }
    return count;
}

// The edge ring's lines in actor.vert that the tests below change.
constexpr const char* kRingDepth = "gl_Position.z = EdgeDepth(v_world) * gl_Position.w;\n}";
constexpr const char* kRingWidth = "float widen = a_unit.z > 0.5 ? 0.75 + sag : -0.75;";

// The edge ring's depth test before its shader (actor.vert's EdgeDepth) rejects no fragment that
// its shader would keep: the frames of the Limbs scene (crossings, a limb in front of another, a
// sphere on a limb) with an arm of tapered round cones bent across a torso, seen from all round
// and from above and below, are the same bytes as with the ring in front of everything (the
// near plane). With no chord in EdgeDepth they are not, so the comparison sees a depth that is
// too far back.
TEST_F(RendererTest, TheEdgeRingsDepthRejectsNothingItsShaderKeeps) {
    scene::FrameScene scene = Limbs();
    const Eigen::Vector3f skin(0.85f, 0.36f, 0.20f), grey(0.7f, 0.7f, 0.7f);
    const Eigen::Vector3f shoulder(0.25f, 1.3f, 0.1f), elbow(0.3f, 1.0f, 0.35f),
        wrist(-0.1f, 0.95f, 0.4f);
    scene.capsules.push_back({{0.0f, 0.8f, 0.05f}, {0.0f, 1.35f, 0.05f}, 0.16f, grey, 0.35f});
    scene.capsules.push_back({shoulder, elbow, 0.065f, skin, 0.35f, 1.0f, 0.045f});
    scene.capsules.push_back({elbow, wrist, 0.045f, skin, 0.35f, 1.0f, 0.03f});
    const std::string near_dir =
        ActorVertexShaderWith("ring_near", kRingDepth, "gl_Position.z = -gl_Position.w;\n}");
    const std::string no_chord_dir =
        ActorVertexShaderWith("ring_no_chord", "2.0 * sqrt(radius * footprint)", "0.0");
    const std::vector<core::Image> in_front = RenderAllRound(scene, near_dir);
    EXPECT_EQ(DifferingFrames(RenderAllRound(scene, ""), in_front), 0);
    EXPECT_GT(DifferingFrames(RenderAllRound(scene, no_chord_dir), in_front), 0);
}

// The edge ring holds every pixel a capsule covers partly: frames of capsules apart from each
// other (a limb, a thin tube, a sphere, a tapered limb seen end-on from some cameras) are the same
// bytes with a ring four times as wide. (Where capsules meet, a crease, the last bits of each
// ray decide which surface is nearer, and a few pixels may flip.) A ring half a pixel narrower
// misses some.
TEST_F(RendererTest, TheEdgeRingHoldsEveryPartlyCoveredPixel) {
    scene::FrameScene scene;
    const Eigen::Vector3f skin(0.85f, 0.36f, 0.20f), blue(0.20f, 0.30f, 0.80f);
    scene.capsules.push_back({{-0.5f, 0.3f, 0.0f}, {-0.4f, 1.5f, 0.0f}, 0.09f, skin, 0.35f});
    scene.capsules.push_back({{0.1f, 0.2f, -0.5f}, {0.2f, 1.6f, -0.5f}, 0.012f, skin, 0.35f});
    scene.capsules.push_back({{0.45f, 0.6f, 0.3f}, {0.45f, 0.6f, 0.3f}, 0.14f, blue, 0.35f});
    scene.capsules.push_back(
        {{0.1f, 1.2f, 0.5f}, {0.1f, 1.25f, 0.9f}, 0.08f, blue, 0.35f, 1.0f, 0.05f});
    scene.camera.target = {0.0, 0.85, 0.0};
    auto ring_of_width = [&](const std::string& name, const std::string& widen) {
        return ActorVertexShaderWith(
            name, kRingWidth, "float widen = a_unit.z > 0.5 ? " + widen + " : -" + widen + ";");
    };
    const std::vector<core::Image> wide = RenderAllRound(scene, ring_of_width("ring_wide", "3.0"));
    EXPECT_EQ(DifferingFrames(RenderAllRound(scene, ""), wide), 0);
    EXPECT_GT(DifferingFrames(RenderAllRound(scene, ring_of_width("ring_narrow", "0.25")), wide),
              0);
}

TEST(Antialiasing, SampleCounts) {
    EXPECT_EQ(SampleCount(Antialiasing::kMsaa2), 2);
    EXPECT_EQ(SampleCount(Antialiasing::kMsaa4), 4);
    EXPECT_EQ(SampleCount(Antialiasing::kMsaa8), 8);
    EXPECT_EQ(SampleCount(Antialiasing::kAnalytic), 1);
    EXPECT_EQ(SampleCount(Antialiasing::kNone), 1);
}

}  // namespace

// Profiling the passes books every pass of every frame, in order, and changes no pixel.
TEST_F(RendererTest, ProfilingThePassesCountsEachPassAndLeavesTheFrameAlone) {
    const scene::FrameScene scene = Limbs();
    const core::Image plain = Render(scene, Antialiasing::kAnalytic);
    RenderSettings settings = Settings(Antialiasing::kAnalytic);
    settings.profile_passes = true;
    auto renderer = Renderer::Create(settings);
    ASSERT_TRUE(renderer) << renderer.error().ToString();
    core::Image image;
    for (int frame = 0; frame < 2; ++frame) ASSERT_TRUE((*renderer)->Render(scene, &image));
    ASSERT_EQ(image.size_bytes(), plain.size_bytes());
    EXPECT_TRUE(std::equal(image.data(), image.data() + image.size_bytes(), plain.data()));
    EXPECT_EQ((*renderer)->profiled_frames(), 2);
    std::vector<std::string> names;
    double fragments = 0;
    for (const PassCost& pass : (*renderer)->pass_costs()) {
        names.push_back(pass.name);
        EXPECT_GE(pass.cpu_s, 0.0) << pass.name;
        fragments += pass.fragments;
    }
    const std::vector<std::string> expected = {"plan",       "shadow",         "floor light",
                                               "background", "shadowed floor", "winner",
                                               "deferred",   "edges",          "resolve"};
    EXPECT_EQ(names, expected);
    EXPECT_GT(fragments, 0.0);  // llvmpipe has the pipeline statistics query
}

}  // namespace mocap::render
