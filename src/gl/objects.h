// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// RAII, move-only owners of GL object names (buffers, vertex arrays, textures, framebuffers,
// shaders, programs, queries), created with the 4.5 direct-state-access calls. Each owner deletes
// its name on destruction; release() gives the name up. They must be destroyed while their context
// is current. Programs are built from GLSL sources with compile and link errors returned as
// ErrorKind::kGl values carrying the driver's log.
#pragma once

#include <string>
#include <string_view>
#include <utility>

#include "core/expected.h"
#include "gl/gl_functions.h"

namespace mocap::gl {

enum class ObjectType { kBuffer, kVertexArray, kTexture, kFramebuffer, kProgram, kQuery };

template <ObjectType kType>
class Object {
  public:
    Object() = default;
    explicit Object(GLuint name) : name_(name) {}
    Object(Object&& other) noexcept : name_(std::exchange(other.name_, 0)) {}
    Object& operator=(Object&& other) noexcept {
        if (this != &other) {
            Reset();
            name_ = std::exchange(other.name_, 0);
        }
        return *this;
    }
    Object(const Object&) = delete;
    Object& operator=(const Object&) = delete;
    ~Object() { Reset(); }

    GLuint id() const { return name_; }
    GLuint release() { return std::exchange(name_, 0); }
    explicit operator bool() const { return name_ != 0; }

    // A new object of this type (texture objects need a target: use CreateTexture). A query
    // name gets its target at its first BeginQuery (glGenQueries: Mesa's glCreateQueries
    // refuses the pipeline statistics targets).
    static Object Create();

  private:
    void Reset();
    GLuint name_ = 0;
};

using Buffer = Object<ObjectType::kBuffer>;
using VertexArray = Object<ObjectType::kVertexArray>;
using Texture = Object<ObjectType::kTexture>;
using Framebuffer = Object<ObjectType::kFramebuffer>;
using Program = Object<ObjectType::kProgram>;
using Query = Object<ObjectType::kQuery>;

Texture CreateTexture(GLenum target);

// A buffer with immutable storage of `bytes` bytes, initialised from `data` (may be null).
Buffer CreateBuffer(std::size_t bytes, const void* data, GLbitfield flags);

// Compiles and links a vertex + fragment program. `name` labels errors ("shaders/scene").
core::Expected<Program> BuildProgram(std::string_view name, std::string_view vertex_source,
                                     std::string_view fragment_source);

// Checks glGetError; an error names `what` ("after the shadow pass").
core::Expected<void> CheckError(std::string_view what);

}  // namespace mocap::gl
