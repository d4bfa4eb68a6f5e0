// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// GLSL sources by file name ("actor.vert"). They live in shaders/ and are embedded in the binary
// at build time (cmake/EmbedShaders.cmake), so an installed binary needs no files; a directory
// given by --shader-dir or $MOCAP_SHADER_DIR overrides them from disk, for editing shaders
// without rebuilding.
#pragma once

#include <string>

#include "core/expected.h"

namespace mocap::render {

struct EmbeddedShader {
    const char* name;
    const char* source;
};
extern const EmbeddedShader kEmbeddedShaders[];
extern const int kNumEmbeddedShaders;

class ShaderLibrary {
  public:
    // `override_dir` empty: $MOCAP_SHADER_DIR if set, else the embedded sources only.
    explicit ShaderLibrary(std::string override_dir = {});

    // The source of `name`, from the override folder when it holds the file.
    core::Expected<std::string> Get(const std::string& name) const;

  private:
    std::string override_dir_;
};

}  // namespace mocap::render
