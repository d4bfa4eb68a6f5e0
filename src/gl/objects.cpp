// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "gl/objects.h"

#include <fmt/format.h>

namespace mocap::gl {

template <ObjectType kType>
void Object<kType>::Reset() {
    if (!name_) return;
    const Functions& f = fn();
    if constexpr (kType == ObjectType::kBuffer) f.DeleteBuffers(1, &name_);
    if constexpr (kType == ObjectType::kVertexArray) f.DeleteVertexArrays(1, &name_);
    if constexpr (kType == ObjectType::kTexture) f.DeleteTextures(1, &name_);
    if constexpr (kType == ObjectType::kFramebuffer) f.DeleteFramebuffers(1, &name_);
    if constexpr (kType == ObjectType::kProgram) f.DeleteProgram(name_);
    if constexpr (kType == ObjectType::kQuery) f.DeleteQueries(1, &name_);
    name_ = 0;
}

template <ObjectType kType>
Object<kType> Object<kType>::Create() {
    GLuint name = 0;
    const Functions& f = fn();
    if constexpr (kType == ObjectType::kBuffer) f.CreateBuffers(1, &name);
    if constexpr (kType == ObjectType::kVertexArray) f.CreateVertexArrays(1, &name);
    if constexpr (kType == ObjectType::kFramebuffer) f.CreateFramebuffers(1, &name);
    if constexpr (kType == ObjectType::kProgram) name = f.CreateProgram();
    if constexpr (kType == ObjectType::kQuery) f.GenQueries(1, &name);
    static_assert(kType != ObjectType::kTexture, "use CreateTexture(target)");
    return Object(name);
}

template class Object<ObjectType::kBuffer>;
template class Object<ObjectType::kVertexArray>;
template class Object<ObjectType::kFramebuffer>;
template class Object<ObjectType::kProgram>;
template class Object<ObjectType::kQuery>;
template void Object<ObjectType::kTexture>::Reset();

Texture CreateTexture(GLenum target) {
    GLuint name = 0;
    fn().CreateTextures(target, 1, &name);
    return Texture(name);
}

Buffer CreateBuffer(std::size_t bytes, const void* data, GLbitfield flags) {
    Buffer buffer = Buffer::Create();
    fn().NamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(bytes), data, flags);
    return buffer;
}

namespace {

core::Expected<GLuint> Compile(std::string_view name, GLenum stage, std::string_view source) {
    const Functions& f = fn();
    const GLuint shader = f.CreateShader(stage);
    const GLchar* text = source.data();
    const GLint length = static_cast<GLint>(source.size());
    f.ShaderSource(shader, 1, &text, &length);
    f.CompileShader(shader);
    GLint ok = GL_FALSE;
    f.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok) return shader;
    GLint log_length = 0;
    f.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &log_length);
    std::string log(static_cast<std::size_t>(std::max(log_length, 1)), '\0');
    f.GetShaderInfoLog(shader, log_length, nullptr, log.data());
    f.DeleteShader(shader);
    while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
    for (char& c : log) {
        if (c == '\n') c = ' ';
    }
    return core::Error(core::ErrorKind::kGl,
                       fmt::format("{} {} shader does not compile: {}", name,
                                   stage == GL_VERTEX_SHADER ? "vertex" : "fragment", log));
}

}  // namespace

core::Expected<Program> BuildProgram(std::string_view name, std::string_view vertex_source,
                                     std::string_view fragment_source) {
    MOCAP_ASSIGN_OR_RETURN(const GLuint vs, Compile(name, GL_VERTEX_SHADER, vertex_source));
    auto fs = Compile(name, GL_FRAGMENT_SHADER, fragment_source);
    const Functions& f = fn();
    if (!fs) {
        f.DeleteShader(vs);  // the vertex shader is ours until it is attached
        return std::move(fs).error();
    }
    Program program = Program::Create();
    f.AttachShader(program.id(), vs);
    f.AttachShader(program.id(), *fs);
    f.LinkProgram(program.id());
    f.DeleteShader(vs);
    f.DeleteShader(*fs);
    GLint ok = GL_FALSE;
    f.GetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint log_length = 0;
        f.GetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &log_length);
        std::string log(static_cast<std::size_t>(std::max(log_length, 1)), '\0');
        f.GetProgramInfoLog(program.id(), log_length, nullptr, log.data());
        return core::Error(core::ErrorKind::kGl,
                           fmt::format("{} program does not link: {}", name, log.c_str()));
    }
    return program;
}

core::Expected<void> CheckError(std::string_view what) {
    const GLenum e = fn().GetError();
    if (e == GL_NO_ERROR) return {};
    if (e == GL_OUT_OF_MEMORY) {
        // Mesa reports a failed allocation (a texture, a framebuffer) so: a resource error like
        // std::bad_alloc (exit 4), not a GL failure.
        return core::Error(core::ErrorKind::kOutput,
                           fmt::format("out of memory (OpenGL) {} (no output was kept)", what));
    }
    return core::Error(core::ErrorKind::kGl, fmt::format("OpenGL error 0x{:04x} {}", e, what));
}

}  // namespace mocap::gl
