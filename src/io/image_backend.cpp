// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_backend.h"

#include <mutex>

#include "core/plugin_module.h"

namespace mocap::io {

core::Expected<const ImageBackend*> GetImageBackend() {
    static std::once_flag once;
    static core::Expected<const ImageBackend*> backend =
        core::Error(core::ErrorKind::kInternal, "image module not loaded");
    std::call_once(once, [] {
        static const core::PluginModule kModule = {"libmocap_oiio.so", "MOCAP_IMAGE_MODULE",
                                                   MOCAP_IMAGE_MODULE_BUILD_PATH,
                                                   "mocap_image_backend_v1", "image support"};
        auto loaded = core::LoadPluginModule(kModule);
        if (!loaded) {
            backend = loaded.error();
        } else {
            backend = static_cast<const ImageBackend*>(*loaded);
        }
    });
    return backend;
}

}  // namespace mocap::io
