mocap_module(scene
    SOURCES camera.cpp frame_scene.cpp
    DEPS mocap_anim mocap_math mocap_core)
