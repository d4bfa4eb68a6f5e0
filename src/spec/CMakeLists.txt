mocap_module(spec
    SOURCES flag_reader.cpp frame_range.cpp look_preset.cpp manifest_reader.cpp scene_reader.cpp
            settings_reference.cpp toml_spec_reader.cpp
            settings_table.cpp warp_text.cpp
    DEPS mocap_io mocap_render mocap_video mocap_gl mocap_scene mocap_sim mocap_bvh mocap_anim mocap_core fmt::fmt
         CLI11::CLI11 tomlplusplus::tomlplusplus)
