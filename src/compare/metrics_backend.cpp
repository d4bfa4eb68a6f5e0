// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/metrics_backend.h"

#include <mutex>

#include "core/plugin_module.h"

namespace mocap::compare {

core::Expected<const MetricsBackend*> GetMetricsBackend() {
    static std::once_flag once;
    static core::Expected<const MetricsBackend*> backend =
        core::Error(core::ErrorKind::kInternal, "metrics module not loaded");
    std::call_once(once, [] {
        static const core::PluginModule kModule = {"libmocap_lavfi.so", "MOCAP_METRICS_MODULE",
                                                   MOCAP_METRICS_MODULE_BUILD_PATH,
                                                   "mocap_metrics_backend_v1", "SSIM/PSNR support"};
        auto loaded = core::LoadPluginModule(kModule);
        if (!loaded) {
            backend = loaded.error();
        } else {
            backend = static_cast<const MetricsBackend*>(*loaded);
        }
    });
    return backend;
}

}  // namespace mocap::compare
