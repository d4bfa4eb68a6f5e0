// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// An offscreen OpenGL 4.5 core context, with no window and no display. Two backends:
//  - OSMesa (default): Mesa's software rasterizer llvmpipe, in process, anywhere;
//  - EGL: Mesa's surfaceless platform here, or an EGL device (NVIDIA's driver) on GPU servers.
// Rendering goes to framebuffer objects; the context's own buffer is a 1x1 placeholder.
// Create() makes the context current on the calling thread. A context is current on one thread
// at a time: Release() it there before MakeCurrent() on another.
//
// Each backend has its own llvmpipe screen, and a screen's rasterizer serves its contexts one
// at a time: two OSMesa contexts on two threads take the sum of their times (measured), while
// an OSMesa and an EGL context render at once. CompanionBackend names the backend a second
// rendering thread uses for that.
#pragma once

#include <memory>
#include <string>

#include "core/expected.h"
#include "gl/gl_functions.h"

namespace mocap::gl {

enum class Backend { kOsMesa, kEgl, kAuto };  // kAuto: EGL, falling back to OSMesa

// The backend whose contexts render in parallel with `backend`'s: the other one.
Backend CompanionBackend(Backend backend);

struct ContextConfig {
    Backend backend = Backend::kOsMesa;
    int major_version = 4;
    int minor_version = 5;
};

class Context {
  public:
    // Makes the context and makes it current. Fails (ErrorKind::kGl, with the backend's reason)
    // when no context of the requested version can be made.
    static core::Expected<std::unique_ptr<Context>> Create(const ContextConfig& config);

    virtual ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    Backend backend() const { return backend_; }
    const std::string& renderer() const { return renderer_; }  // GL_RENDERER
    const std::string& version() const { return version_; }    // GL_VERSION
    const Functions& functions() const { return functions_; }
    // Whether GL_RENDERER is Mesa's llvmpipe (software rendering on the CPU's cores).
    bool software() const;

    // Makes this context (and its entry points, gl::fn()) current on the calling thread; fails
    // (kGl) if the backend refuses. Release() leaves the calling thread with no context.
    core::Expected<void> MakeCurrent();
    void Release();

  protected:
    Context() = default;
    // The backend's own calls behind MakeCurrent and Release (a null context for the latter).
    virtual bool BindCurrent() = 0;
    virtual void UnbindCurrent() = 0;
    // Loads the entry points, reads GL_RENDERER/GL_VERSION, and makes the table current.
    core::Expected<void> Finish(Backend backend, GetProcAddressFn get_proc);

  private:
    Backend backend_ = Backend::kOsMesa;
    std::string renderer_;
    std::string version_;
    Functions functions_;
};

}  // namespace mocap::gl
