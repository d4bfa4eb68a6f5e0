mocap_module(compare
    SOURCES compare_input.cpp comparison.cpp metrics_backend.cpp report_entry.cpp json_report.cpp
            junit_report.cpp html_report.cpp report_files.cpp golden_store.cpp
    DEPS mocap_spec mocap_video mocap_io mocap_core fmt::fmt PkgConfig::FFmpeg pugixml::pugixml
         nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
target_compile_definitions(mocap_compare PRIVATE
    MOCAP_METRICS_MODULE_BUILD_PATH="$<TARGET_FILE:mocap_lavfi>")

# libavfilter is reached only through this module, loaded on first use (see metrics_backend.h).
add_library(mocap_lavfi MODULE lavfi/lavfi_metrics.cpp)
target_include_directories(mocap_lavfi PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mocap_lavfi PRIVATE mocap_core fmt::fmt PkgConfig::AVFilter PkgConfig::FFmpeg
                                          mocap_warnings)
set_target_properties(mocap_lavfi PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(mocap_compare mocap_lavfi)
install(TARGETS mocap_lavfi LIBRARY DESTINATION lib/mocap-render)
