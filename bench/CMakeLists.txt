# Google Benchmark programs. They print figures; they are not tests and never run in CTest.
add_executable(fk_benchmark fk_benchmark.cpp)
target_link_libraries(fk_benchmark PRIVATE mocap_acclaim mocap_anim benchmark::benchmark
                                           mocap_warnings)
target_compile_definitions(fk_benchmark PRIVATE
    MOCAP_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/mocap"
    MOCAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(render_benchmark render_benchmark.cpp)
target_link_libraries(render_benchmark PRIVATE mocap_spec mocap_render mocap_video mocap_gl mocap_scene mocap_acclaim
                                               mocap_anim mocap_warnings)
target_compile_definitions(render_benchmark PRIVATE MOCAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
