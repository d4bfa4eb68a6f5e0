// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/plugin_module.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace mocap::core {
namespace {

std::vector<std::string> Candidates(const PluginModule& module) {
    std::vector<std::string> paths;
    if (const char* env = std::getenv(module.env_var); env && *env) paths.push_back(env);
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto dir = exe.parent_path();
        paths.push_back((dir / module.file_name).string());
        paths.push_back((dir / ".." / "lib" / "mocap-render" / module.file_name).string());
    }
    paths.push_back(module.build_path);
    return paths;
}

}  // namespace

Expected<const void*> LoadPluginModule(const PluginModule& module) {
    std::string tried;
    for (const std::string& path : Candidates(module)) {
        if (!std::filesystem::exists(path)) {
            tried += (tried.empty() ? "" : ", ") + path;
            continue;
        }
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            return Error(ErrorKind::kInternal,
                         fmt::format("cannot load the module {}: {}", path, dlerror()));
        }
        using Entry = const void* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, module.entry));
        if (!entry) {
            return Error(
                ErrorKind::kInternal,
                fmt::format("{} is not a mocap-render module (no {})", path, module.entry));
        }
        return entry();
    }
    return Error(ErrorKind::kInternal,
                 fmt::format("{} ({}) not found (looked in {}; set {} to its path)", module.what,
                             module.file_name, tried, module.env_var));
}

}  // namespace mocap::core
