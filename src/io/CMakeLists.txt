mocap_module(io
    SOURCES image_compare.cpp image_file.cpp image_sequence_sink.cpp
    DEPS mocap_core fmt::fmt PkgConfig::OpenImageIO)
