// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Loading a part of the program that lives in its own shared module (dlopen), so that a heavy
// library's dependency tree costs nothing for the commands that never need it: OpenImageIO
// (io/image_backend.h) and libavfilter (compare/metrics_backend.h).
//
// A module is looked for, in order: the environment variable's path; beside the executable; in
// ../lib/mocap-render/ from the executable (an installed tree); where the build put it.
#pragma once

#include <string>

#include "core/expected.h"

namespace mocap::core {

struct PluginModule {
    const char* file_name;   // "libmocap_oiio.so"
    const char* env_var;     // "MOCAP_IMAGE_MODULE": overrides the search
    const char* build_path;  // where the build wrote it
    const char* entry;       // the exported function returning the module's table
    const char* what;        // for errors: "image support"
};

// Loads the module (never unloaded: the libraries behind it keep process-wide state) and returns
// what its entry function returns; a kInternal error naming the places searched when it cannot be
// found or loaded. Not cached: callers load once (std::call_once).
Expected<const void*> LoadPluginModule(const PluginModule& module);

}  // namespace mocap::core
