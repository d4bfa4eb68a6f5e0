mocap_module(sim
    SOURCES ball.cpp
    DEPS mocap_anim mocap_math mocap_core fmt::fmt)
