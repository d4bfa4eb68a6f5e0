mocap_module(batch
    SOURCES clip_list.cpp clip_record.cpp gallery.cpp
    DEPS mocap_spec mocap_video mocap_core fmt::fmt nlohmann_json::nlohmann_json PkgConfig::FFmpeg)
target_compile_definitions(mocap_batch PRIVATE MOCAP_VERSION="${PROJECT_VERSION}")
