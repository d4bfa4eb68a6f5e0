# libFuzzer targets (clang only), built with -DMOCAP_BUILD_FUZZERS=ON; scripts/fuzz runs them.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOCAP_BUILD_FUZZERS needs clang (CXX=clang++; Debian package clang)")
endif()
foreach(target asf_fuzz amc_fuzz bvh_fuzz scene_fuzz settings_fuzz manifest_fuzz)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE mocap_acclaim mocap_anim mocap_warnings)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(${target} PRIVATE MOCAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endforeach()
# The scene reader lives in the app module (toml++).
target_link_libraries(scene_fuzz PRIVATE mocap_spec)
# Batch manifests: scenes per clip over the defaults.
target_link_libraries(manifest_fuzz PRIVATE mocap_spec)
# Flags and scene texts of edge numbers through both front ends, the stage and the camera.
target_link_libraries(settings_fuzz PRIVATE mocap_spec)
# The BVH reader is a module of its own.
target_link_libraries(bvh_fuzz PRIVATE mocap_bvh)
