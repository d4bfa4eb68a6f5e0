mocap_module(gl
    SOURCES context.cpp gl_functions.cpp objects.cpp
    DEPS mocap_core fmt::fmt PkgConfig::OSMesa PkgConfig::EGL)
