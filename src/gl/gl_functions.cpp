// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "gl/gl_functions.h"

#include "core/check.h"

namespace mocap::gl {
namespace {

thread_local const Functions* current = nullptr;

}  // namespace

const char* LoadFunctions(GetProcAddressFn get_proc, Functions* table) {
#define MOCAP_GL_LOAD(type, name)                               \
    table->name = reinterpret_cast<type>(get_proc("gl" #name)); \
    if (!table->name) return "gl" #name;
    MOCAP_GL_FUNCTIONS(MOCAP_GL_LOAD)
#undef MOCAP_GL_LOAD
    return nullptr;
}

const Functions& fn() {
    CHECK(current != nullptr);  // no GL context is current on this thread
    return *current;
}

const Functions* CurrentFunctions() { return current; }

void SetCurrentFunctions(const Functions* table) { current = table; }

}  // namespace mocap::gl
