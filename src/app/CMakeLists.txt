mocap_module(app
    SOURCES actor_loader.cpp compare_command.cpp concat_command.cpp exit_code.cpp info_command.cpp
            joints_command.cpp render_command.cpp render_sinks.cpp render_threads.cpp render_views.cpp
            settings_command.cpp stage_loader.cpp warp_command.cpp batch_command.cpp
            batch_runner.cpp golden_command.cpp
    DEPS mocap_compare mocap_batch mocap_spec mocap_pipeline mocap_render mocap_sim mocap_video mocap_io mocap_gl mocap_scene
         mocap_bvh mocap_acclaim mocap_anim mocap_core fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)

target_compile_definitions(mocap_app PRIVATE MOCAP_VERSION="${PROJECT_VERSION}")

add_executable(mocap-render main.cpp)
target_compile_definitions(mocap-render PRIVATE MOCAP_VERSION="${PROJECT_VERSION}")
target_link_libraries(mocap-render PRIVATE mocap_app CLI11::CLI11 mocap_warnings)
set_target_properties(mocap-render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS mocap-render RUNTIME DESTINATION bin)
