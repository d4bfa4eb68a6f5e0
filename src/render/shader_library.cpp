// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "render/shader_library.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>

#include "core/file_io.h"

namespace mocap::render {

ShaderLibrary::ShaderLibrary(std::string override_dir) : override_dir_(std::move(override_dir)) {
    if (override_dir_.empty()) {
        if (const char* env = std::getenv("MOCAP_SHADER_DIR"); env && *env) override_dir_ = env;
    }
}

core::Expected<std::string> ShaderLibrary::Get(const std::string& name) const {
    if (!override_dir_.empty()) {
        const std::string path = (std::filesystem::path(override_dir_) / name).string();
        if (std::filesystem::exists(path)) return core::ReadTextFile(path, 1 << 20);
    }
    for (int i = 0; i < kNumEmbeddedShaders; ++i) {
        if (name == kEmbeddedShaders[i].name) return std::string(kEmbeddedShaders[i].source);
    }
    return core::Error(core::ErrorKind::kInternal, fmt::format("no shader named {}", name));
}

}  // namespace mocap::render
