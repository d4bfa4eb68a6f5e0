mocap_module(math
    SOURCES rotation.cpp
    DEPS mocap_core Eigen3::Eigen)
