mocap_module(bvh
    SOURCES bvh_parser.cpp bvh_writer.cpp
    DEPS mocap_acclaim mocap_anim mocap_math mocap_core fmt::fmt)
