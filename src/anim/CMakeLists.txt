mocap_module(anim
    SOURCES body_parts.cpp bone_roles.cpp channel.cpp clip.cpp euler_export.cpp forward_kinematics.cpp raw_motion.cpp raw_skeleton.cpp sampling.cpp time_map.cpp
            skeleton.cpp
    DEPS mocap_math mocap_core fmt::fmt)
