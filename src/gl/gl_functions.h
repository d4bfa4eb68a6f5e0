// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The OpenGL 4.5 core entry points the renderer uses, loaded through the context's
// GetProcAddress (OSMesa or EGL) into a table. Only gl/ and render/ include this header. Code
// calls them as `gl::fn().CreateBuffers(...)`; fn() is the table of the context current on this
// thread (set by Context::MakeCurrent), and a missing table is a programmer error.
#pragma once

#include <GL/glcorearb.h>

namespace mocap::gl {

#define MOCAP_GL_FUNCTIONS(X)                                                        \
    X(PFNGLGETSTRINGPROC, GetString)                                                 \
    X(PFNGLGETINTEGERVPROC, GetIntegerv)                                             \
    X(PFNGLGETERRORPROC, GetError)                                                   \
    X(PFNGLENABLEPROC, Enable)                                                       \
    X(PFNGLDISABLEPROC, Disable)                                                     \
    X(PFNGLVIEWPORTPROC, Viewport)                                                   \
    X(PFNGLSCISSORPROC, Scissor)                                                     \
    X(PFNGLCLEARPROC, Clear)                                                         \
    X(PFNGLCLEARCOLORPROC, ClearColor)                                               \
    X(PFNGLCLEARDEPTHPROC, ClearDepth)                                               \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                                 \
    X(PFNGLDEPTHMASKPROC, DepthMask)                                                 \
    X(PFNGLCULLFACEPROC, CullFace)                                                   \
    X(PFNGLFRONTFACEPROC, FrontFace)                                                 \
    X(PFNGLPOLYGONOFFSETPROC, PolygonOffset)                                         \
    X(PFNGLFINISHPROC, Finish)                                                       \
    X(PFNGLGENQUERIESPROC, GenQueries)                                               \
    X(PFNGLDELETEQUERIESPROC, DeleteQueries)                                         \
    X(PFNGLBEGINQUERYPROC, BeginQuery)                                               \
    X(PFNGLENDQUERYPROC, EndQuery)                                                   \
    X(PFNGLGETQUERYOBJECTUI64VPROC, GetQueryObjectui64v)                             \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                             \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                               \
    X(PFNGLCREATEBUFFERSPROC, CreateBuffers)                                         \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                         \
    X(PFNGLNAMEDBUFFERSTORAGEPROC, NamedBufferStorage)                               \
    X(PFNGLNAMEDBUFFERSUBDATAPROC, NamedBufferSubData)                               \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                               \
    X(PFNGLCREATEVERTEXARRAYSPROC, CreateVertexArrays)                               \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                               \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                     \
    X(PFNGLVERTEXARRAYVERTEXBUFFERPROC, VertexArrayVertexBuffer)                     \
    X(PFNGLVERTEXARRAYELEMENTBUFFERPROC, VertexArrayElementBuffer)                   \
    X(PFNGLENABLEVERTEXARRAYATTRIBPROC, EnableVertexArrayAttrib)                     \
    X(PFNGLVERTEXARRAYATTRIBFORMATPROC, VertexArrayAttribFormat)                     \
    X(PFNGLVERTEXARRAYATTRIBBINDINGPROC, VertexArrayAttribBinding)                   \
    X(PFNGLVERTEXARRAYBINDINGDIVISORPROC, VertexArrayBindingDivisor)                 \
    X(PFNGLCREATETEXTURESPROC, CreateTextures)                                       \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                       \
    X(PFNGLTEXTURESTORAGE2DPROC, TextureStorage2D)                                   \
    X(PFNGLTEXTUREBUFFERPROC, TextureBuffer)                                         \
    X(PFNGLTEXTURESTORAGE2DMULTISAMPLEPROC, TextureStorage2DMultisample)             \
    X(PFNGLTEXTUREPARAMETERIPROC, TextureParameteri)                                 \
    X(PFNGLTEXTURESUBIMAGE2DPROC, TextureSubImage2D)                                 \
    X(PFNGLTEXTURESUBIMAGE3DPROC, TextureSubImage3D)                                 \
    X(PFNGLGENERATETEXTUREMIPMAPPROC, GenerateTextureMipmap)                         \
    X(PFNGLTEXTUREPARAMETERFVPROC, TextureParameterfv)                               \
    X(PFNGLBINDTEXTUREUNITPROC, BindTextureUnit)                                     \
    X(PFNGLCREATEFRAMEBUFFERSPROC, CreateFramebuffers)                               \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                               \
    X(PFNGLNAMEDFRAMEBUFFERTEXTUREPROC, NamedFramebufferTexture)                     \
    X(PFNGLNAMEDFRAMEBUFFERDRAWBUFFERPROC, NamedFramebufferDrawBuffer)               \
    X(PFNGLNAMEDFRAMEBUFFERREADBUFFERPROC, NamedFramebufferReadBuffer)               \
    X(PFNGLCHECKNAMEDFRAMEBUFFERSTATUSPROC, CheckNamedFramebufferStatus)             \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                     \
    X(PFNGLBLITNAMEDFRAMEBUFFERPROC, BlitNamedFramebuffer)                           \
    X(PFNGLTEXTUREBARRIERPROC, TextureBarrier)                                       \
    X(PFNGLCREATESHADERPROC, CreateShader)                                           \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                           \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                         \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                             \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                   \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                           \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                         \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                           \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                             \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                           \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                 \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                         \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                               \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                               \
    X(PFNGLPROGRAMUNIFORM1IPROC, ProgramUniform1i)                                   \
    X(PFNGLPROGRAMUNIFORM1FPROC, ProgramUniform1f)                                   \
    X(PFNGLPROGRAMUNIFORM2FVPROC, ProgramUniform2fv)                                 \
    X(PFNGLPROGRAMUNIFORM3FVPROC, ProgramUniform3fv)                                 \
    X(PFNGLPROGRAMUNIFORM4FVPROC, ProgramUniform4fv)                                 \
    X(PFNGLPROGRAMUNIFORMMATRIX3FVPROC, ProgramUniformMatrix3fv)                     \
    X(PFNGLPROGRAMUNIFORMMATRIX4FVPROC, ProgramUniformMatrix4fv)                     \
    X(PFNGLDRAWARRAYSPROC, DrawArrays)                                               \
    X(PFNGLDRAWELEMENTSINSTANCEDPROC, DrawElementsInstanced)                         \
    X(PFNGLDRAWELEMENTSINSTANCEDBASEINSTANCEPROC, DrawElementsInstancedBaseInstance) \
    X(PFNGLBLENDFUNCSEPARATEPROC, BlendFuncSeparate)                                 \
    X(PFNGLSTENCILFUNCPROC, StencilFunc)                                             \
    X(PFNGLSTENCILOPPROC, StencilOp)                                                 \
    X(PFNGLCLEARSTENCILPROC, ClearStencil)                                           \
    X(PFNGLCLEARTEXIMAGEPROC, ClearTexImage)                                         \
    X(PFNGLCOPYIMAGESUBDATAPROC, CopyImageSubData)                                   \
    X(PFNGLDRAWARRAYSINSTANCEDPROC, DrawArraysInstanced)                             \
    X(PFNGLCOLORMASKPROC, ColorMask)                                                 \
    X(PFNGLFENCESYNCPROC, FenceSync)                                                 \
    X(PFNGLCLIENTWAITSYNCPROC, ClientWaitSync)                                       \
    X(PFNGLDELETESYNCPROC, DeleteSync)

struct Functions {
#define MOCAP_GL_DECLARE(type, name) type name = nullptr;
    MOCAP_GL_FUNCTIONS(MOCAP_GL_DECLARE)
#undef MOCAP_GL_DECLARE
};

// Fills `table` through `get_proc`; returns the name of the first entry point it could not find,
// or nullptr when all were found.
using GetProcAddressFn = void* (*)(const char* name);
const char* LoadFunctions(GetProcAddressFn get_proc, Functions* table);

// The table of the context current on this thread.
const Functions& fn();
const Functions* CurrentFunctions();  // nullptr when none
void SetCurrentFunctions(const Functions* table);

}  // namespace mocap::gl
