# One static library per module; dependencies point one way (see STYLE.md):
#   app -> spec, pipeline, render, video, io, acclaim, scene ...;  spec -> render, video, gl,
#   scene, sim, anim;  scene -> sim -> anim -> math -> core;  acclaim -> anim (Raw* only).
function(mocap_module name)
    cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
    add_library(mocap_${name} STATIC ${ARG_SOURCES})
    target_include_directories(mocap_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(mocap_${name} PUBLIC ${ARG_DEPS} PRIVATE mocap_warnings)
endfunction()

add_subdirectory(core)
add_subdirectory(math)
add_subdirectory(anim)
add_subdirectory(acclaim)
add_subdirectory(bvh)
add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(gl)
add_subdirectory(render)
add_subdirectory(io)
add_subdirectory(video)
add_subdirectory(pipeline)
add_subdirectory(spec)
add_subdirectory(app)
