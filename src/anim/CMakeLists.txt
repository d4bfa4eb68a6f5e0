mocap_module(anim
    SOURCES channel.cpp clip.cpp forward_kinematics.cpp raw_motion.cpp raw_skeleton.cpp sampling.cpp
            skeleton.cpp
    DEPS mocap_math mocap_core fmt::fmt)
