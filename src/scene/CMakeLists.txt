mocap_module(scene
    SOURCES camera.cpp frame_scene.cpp framing.cpp stage.cpp trails.cpp
    DEPS mocap_sim mocap_anim mocap_math mocap_core)
