// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Headless contexts on both backends, GL errors as values, and the renderer on each backend.
#include "gl/context.h"

#include <gtest/gtest.h>

#include "gl/objects.h"
#include "render/renderer.h"

namespace mocap::gl {
namespace {

scene::FrameScene OneCapsule() {
    scene::FrameScene s;
    s.capsules.push_back({{0, 0.2f, 0}, {0, 1.6f, 0}, 0.1f, {0.8f, 0.3f, 0.2f}, 0.3f});
    s.camera.eye = {0, 1.2, 4};
    s.camera.target = {0, 0.9, 0};
    return s;
}

core::Expected<core::Image> RenderWith(Backend backend) {
    auto context = Context::Create({backend, 4, 5});
    if (!context) return context.error();
    render::RenderSettings settings;
    settings.width = 96;
    settings.height = 64;
    auto renderer = render::Renderer::Create(settings);
    if (!renderer) return renderer.error();
    core::Image image;
    if (auto ok = (*renderer)->Render(OneCapsule(), &image); !ok) return ok.error();
    return image;
}

TEST(Context, OsMesaGivesA45CoreContext) {
    auto context = Context::Create({Backend::kOsMesa, 4, 5});
    ASSERT_TRUE(context) << context.error().ToString();
    EXPECT_EQ((*context)->backend(), Backend::kOsMesa);
    EXPECT_EQ((*context)->version().rfind("4.5", 0), 0u) << (*context)->version();
    EXPECT_NE((*context)->version().find("Core Profile"), std::string::npos);
    EXPECT_FALSE((*context)->renderer().empty());
    EXPECT_TRUE(CheckError("after creating the context"));
}

TEST(Context, ShaderErrorsAreValuesWithTheCompilerLog) {
    auto context = Context::Create({Backend::kOsMesa, 4, 5});
    ASSERT_TRUE(context);
    auto program = BuildProgram("broken", "#version 450 core\nvoid main() { gl_Position = 1; }",
                                "#version 450 core\nout vec4 c; void main() { c = vec4(1); }");
    ASSERT_FALSE(program);
    EXPECT_EQ(program.error().kind(), core::ErrorKind::kGl);
    EXPECT_NE(program.error().message().find("broken vertex shader does not compile"),
              std::string::npos)
        << program.error().message();
}

TEST(Renderer, RejectsAbsurdSizes) {
    auto context = Context::Create({Backend::kOsMesa, 4, 5});
    ASSERT_TRUE(context);
    render::RenderSettings settings;
    settings.width = 100000;
    auto renderer = render::Renderer::Create(settings);
    ASSERT_FALSE(renderer);
    EXPECT_EQ(renderer.error().kind(), core::ErrorKind::kUsage);
}

// The frame has the capsule in the middle on the sky, and EGL (surfaceless Mesa here) renders
// the same picture as OSMesa.
TEST(Renderer, OsMesaAndEglAgree) {
    auto osmesa = RenderWith(Backend::kOsMesa);
    ASSERT_TRUE(osmesa) << osmesa.error().ToString();
    const core::Image& a = *osmesa;
    const std::uint8_t* centre = a.data() + (32 * 96 + 48) * 4;
    EXPECT_GT(centre[0], centre[2]) << "the orange capsule is at the centre";
    const std::uint8_t* corner = a.data() + (2 * 96 + 2) * 4;
    EXPECT_GT(corner[2], corner[0]) << "blue sky at the top left";
    auto egl = RenderWith(Backend::kEgl);
    if (!egl) GTEST_SKIP() << "no EGL display here: " << egl.error().ToString();
    ASSERT_EQ(egl->size_bytes(), a.size_bytes());
    int max_delta = 0;
    for (std::size_t i = 0; i < a.size_bytes(); ++i) {
        max_delta = std::max(max_delta, std::abs(int(a.data()[i]) - int(egl->data()[i])));
    }
    EXPECT_LE(max_delta, 2);
}

}  // namespace
}  // namespace mocap::gl
