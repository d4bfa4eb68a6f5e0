// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "gl/context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <fmt/format.h>

#include <cstring>
#include <vector>

namespace mocap::gl {
namespace {

core::Error ContextError(std::string message) {
    return core::Error(core::ErrorKind::kGl, std::move(message));
}

void* OsMesaProc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
void* EglProc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

class OsMesaBackend final : public Context {
  public:
    static core::Expected<std::unique_ptr<Context>> Create(const ContextConfig& config) {
        const int attribs[] = {OSMESA_FORMAT,
                               OSMESA_RGBA,
                               OSMESA_DEPTH_BITS,
                               0,
                               OSMESA_PROFILE,
                               OSMESA_CORE_PROFILE,
                               OSMESA_CONTEXT_MAJOR_VERSION,
                               config.major_version,
                               OSMESA_CONTEXT_MINOR_VERSION,
                               config.minor_version,
                               0};
        OsMesaBackend* self = new OsMesaBackend();
        std::unique_ptr<Context> owner(self);
        self->context_ = OSMesaCreateContextAttribs(attribs, nullptr);
        if (!self->context_) {
            return ContextError(
                fmt::format("OSMesa could not create an OpenGL {}.{} core context "
                            "(is libosmesa6 from Mesa installed?)",
                            config.major_version, config.minor_version));
        }
        if (!self->BindCurrent()) return ContextError("OSMesaMakeCurrent failed");
        MOCAP_TRY(self->Finish(Backend::kOsMesa, &OsMesaProc));
        return owner;
    }
    ~OsMesaBackend() override {
        if (context_) OSMesaDestroyContext(context_);
    }

  private:
    bool BindCurrent() override {
        return OSMesaMakeCurrent(context_, placeholder_, GL_UNSIGNED_BYTE, 1, 1);
    }
    void UnbindCurrent() override { OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0); }

    ::OSMesaContext context_ = nullptr;
    unsigned char placeholder_[4] = {};
};

class EglContext final : public Context {
  public:
    static core::Expected<std::unique_ptr<Context>> Create(const ContextConfig& config) {
        EglContext* self = new EglContext();
        std::unique_ptr<Context> owner(self);
        MOCAP_TRY(self->Init(config));
        return owner;
    }
    ~EglContext() override {
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
    }

  private:
    core::Expected<void> Init(const ContextConfig& config) {
        // An EGL device (a GPU, or Mesa's software device) first, then the surfaceless platform.
        auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        auto query_devices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (!get_platform_display) return ContextError("EGL lacks eglGetPlatformDisplayEXT");
        if (query_devices) {
            EGLDeviceEXT devices[8];
            EGLint count = 0;
            if (query_devices(8, devices, &count) && count > 0) {
                display_ = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
            }
        }
        EGLint major = 0, minor = 0;
        if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
            display_ =
                get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
            if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
                display_ = EGL_NO_DISPLAY;
                return ContextError(
                    "EGL: no device and no surfaceless display could be "
                    "initialised (is libegl-mesa0 installed?)");
            }
        }
        if (!eglBindAPI(EGL_OPENGL_API)) return ContextError("EGL: OpenGL API not available");
        const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLConfig egl_config = nullptr;
        EGLint num_configs = 0;
        const bool have_config =
            eglChooseConfig(display_, config_attribs, &egl_config, 1, &num_configs) &&
            num_configs > 0;
        const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                          config.major_version,
                                          EGL_CONTEXT_MINOR_VERSION,
                                          config.minor_version,
                                          EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                          EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                          EGL_NONE};
        context_ = eglCreateContext(display_, have_config ? egl_config : EGL_NO_CONFIG_KHR,
                                    EGL_NO_CONTEXT, context_attribs);
        if (context_ == EGL_NO_CONTEXT) {
            return ContextError(
                fmt::format("EGL could not create an OpenGL {}.{} core context "
                            "(error 0x{:x})",
                            config.major_version, config.minor_version, eglGetError()));
        }
        if (!BindCurrent()) return ContextError("eglMakeCurrent without a surface failed");
        return Finish(Backend::kEgl, &EglProc);
    }

    bool BindCurrent() override {
        // EGL skips making current a context it holds current on this thread, but another
        // backend (OSMesa) may have taken the thread's GL dispatch since: release it first.
        if (eglGetCurrentContext() == context_) UnbindCurrent();
        return eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
    }
    void UnbindCurrent() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

Backend CompanionBackend(Backend backend) {
    return backend == Backend::kOsMesa ? Backend::kEgl : Backend::kOsMesa;
}

Context::~Context() {
    if (CurrentFunctions() == &functions_) SetCurrentFunctions(nullptr);
}

bool Context::software() const { return renderer_.rfind("llvmpipe", 0) == 0; }

core::Expected<void> Context::MakeCurrent() {
    if (!BindCurrent()) {
        return ContextError(fmt::format("could not make the {} context current",
                                        backend_ == Backend::kEgl ? "EGL" : "OSMesa"));
    }
    SetCurrentFunctions(&functions_);
    return {};
}

void Context::Release() {
    UnbindCurrent();
    if (CurrentFunctions() == &functions_) SetCurrentFunctions(nullptr);
}

core::Expected<void> Context::Finish(Backend backend, GetProcAddressFn get_proc) {
    backend_ = backend;
    if (const char* missing = LoadFunctions(get_proc, &functions_)) {
        return ContextError(fmt::format("the OpenGL context lacks {}", missing));
    }
    SetCurrentFunctions(&functions_);
    auto text = [&](GLenum name) {
        const GLubyte* s = functions_.GetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    renderer_ = text(GL_RENDERER);
    version_ = text(GL_VERSION);
    return {};
}

core::Expected<std::unique_ptr<Context>> Context::Create(const ContextConfig& config) {
    switch (config.backend) {
        case Backend::kOsMesa:
            return OsMesaBackend::Create(config);
        case Backend::kEgl:
            return EglContext::Create(config);
        case Backend::kAuto: {
            auto egl = EglContext::Create(config);
            if (egl) return egl;
            return OsMesaBackend::Create(config);
        }
    }
    return ContextError("unknown GL backend");
}

}  // namespace mocap::gl
