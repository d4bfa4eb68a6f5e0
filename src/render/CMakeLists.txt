# Shaders are embedded at build time; editing shaders/ regenerates the file.
file(GLOB MOCAP_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert
     ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
string(REPLACE ";" "|" shader_list "${MOCAP_SHADER_FILES}")
add_custom_command(
    OUTPUT ${embedded}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${embedded} -DSHADERS=${shader_list}
            -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    VERBATIM
    DEPENDS ${MOCAP_SHADER_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShaders.cmake
    COMMENT "Embedding shaders")
mocap_module(render
    SOURCES renderer.cpp shader_library.cpp ${embedded}
    DEPS mocap_gl mocap_scene mocap_core fmt::fmt)
