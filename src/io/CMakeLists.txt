mocap_module(io
    SOURCES contact_sheet_sink.cpp image_backend.cpp image_compare.cpp image_file.cpp
            image_sequence_sink.cpp
    DEPS mocap_core fmt::fmt)

# OpenImageIO is reached only through this module, loaded on first use (see image_backend.h).
add_library(mocap_oiio MODULE oiio/oiio_image_file.cpp oiio/oiio_image_compare.cpp oiio/oiio_label.cpp
                              oiio/oiio_module.cpp)
target_include_directories(mocap_oiio PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mocap_oiio PRIVATE mocap_core fmt::fmt PkgConfig::OpenImageIO mocap_warnings)
set_target_properties(mocap_oiio PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(mocap_io PRIVATE
    MOCAP_IMAGE_MODULE_BUILD_PATH="$<TARGET_FILE:mocap_oiio>")
# Whoever links mocap_io needs the module built.
add_dependencies(mocap_io mocap_oiio)
install(TARGETS mocap_oiio LIBRARY DESTINATION lib/mocap-render)
