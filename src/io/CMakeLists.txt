mocap_module(io
    SOURCES image_compare.cpp image_file.cpp
    DEPS mocap_core fmt::fmt PkgConfig::OpenImageIO)
