mocap_module(app
    SOURCES actor_loader.cpp ball_options.cpp concat_command.cpp exit_code.cpp frame_pipeline.cpp frame_range.cpp
            info_command.cpp interrupt.cpp joints_command.cpp compare_command.cpp progress.cpp
            render_command.cpp scene_file.cpp stage.cpp warp_command.cpp warp_options.cpp
    DEPS mocap_render mocap_sim mocap_video mocap_io mocap_gl mocap_scene mocap_acclaim mocap_anim mocap_core fmt::fmt
         CLI11::CLI11 tomlplusplus::tomlplusplus)

add_executable(mocap-render main.cpp)
target_link_libraries(mocap-render PRIVATE mocap_app CLI11::CLI11 mocap_warnings)
set_target_properties(mocap-render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS mocap-render RUNTIME DESTINATION bin)
