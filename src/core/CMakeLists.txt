mocap_module(core
    SOURCES check.cpp crash_cleanup.cpp error.cpp file_io.cpp html.cpp plugin_module.cpp
    DEPS fmt::fmt ${CMAKE_DL_LIBS})
# Linked into the OpenImageIO module (a shared object) as well as the executable.
set_target_properties(mocap_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
