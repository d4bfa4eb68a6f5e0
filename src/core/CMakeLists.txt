mocap_module(core
    SOURCES check.cpp error.cpp file_io.cpp
    DEPS fmt::fmt)
