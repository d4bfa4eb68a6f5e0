// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_backend.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

namespace mocap::io {
namespace {

constexpr const char* kModuleName = "libmocap_oiio.so";

std::vector<std::string> Candidates() {
    std::vector<std::string> paths;
    if (const char* env = std::getenv("MOCAP_IMAGE_MODULE"); env && *env) paths.push_back(env);
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const auto dir = exe.parent_path();
        paths.push_back((dir / kModuleName).string());
        paths.push_back((dir / ".." / "lib" / "mocap-render" / kModuleName).string());
    }
    paths.push_back(MOCAP_IMAGE_MODULE_BUILD_PATH);
    return paths;
}

core::Expected<const ImageBackend*> Load() {
    std::string tried;
    for (const std::string& path : Candidates()) {
        if (!std::filesystem::exists(path)) {
            tried += (tried.empty() ? "" : ", ") + path;
            continue;
        }
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            return core::Error(core::ErrorKind::kInternal,
                               fmt::format("cannot load the image module {}: {}", path, dlerror()));
        }
        using Entry = const ImageBackend* (*)();
        auto entry = reinterpret_cast<Entry>(dlsym(handle, "mocap_image_backend_v1"));
        if (!entry) {
            return core::Error(core::ErrorKind::kInternal,
                               fmt::format("{} is not a mocap-render image module", path));
        }
        return entry();  // never unloaded: OIIO keeps process-wide state
    }
    return core::Error(core::ErrorKind::kInternal,
                       fmt::format("image support ({}) not found (looked in {}; set "
                                   "MOCAP_IMAGE_MODULE to its path)",
                                   kModuleName, tried));
}

}  // namespace

core::Expected<const ImageBackend*> GetImageBackend() {
    static std::once_flag once;
    static core::Expected<const ImageBackend*> backend =
        core::Error(core::ErrorKind::kInternal, "image module not loaded");
    std::call_once(once, [] { backend = Load(); });
    return backend;
}

}  // namespace mocap::io
