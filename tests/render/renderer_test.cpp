// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The renderer in process (OSMesa): which settings it accepts, what each antialiasing mode
// draws, measured against a 4x4 supersampled reference, and which surface of a capsule is seen.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/srgb.h"
#include "gl/context.h"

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

    core::Image Render(const scene::FrameScene& scene, Antialiasing aa, int width = kWidth,
                       int height = kHeight) {
        RenderSettings settings;
        settings.width = width;
        settings.height = height;
        settings.antialiasing = aa;
        auto renderer = Renderer::Create(settings);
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

// Analytic coverage is at least as close to the supersampled truth as 4x multisampling, and
// far closer than one sample per pixel.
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

TEST(Antialiasing, SampleCounts) {
    EXPECT_EQ(SampleCount(Antialiasing::kMsaa2), 2);
    EXPECT_EQ(SampleCount(Antialiasing::kMsaa4), 4);
    EXPECT_EQ(SampleCount(Antialiasing::kMsaa8), 8);
    EXPECT_EQ(SampleCount(Antialiasing::kAnalytic), 1);
    EXPECT_EQ(SampleCount(Antialiasing::kNone), 1);
}

}  // namespace
}  // namespace mocap::render
