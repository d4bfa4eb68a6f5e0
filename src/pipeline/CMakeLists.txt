mocap_module(pipeline
    SOURCES frame_pipeline.cpp interrupt.cpp progress.cpp
    DEPS mocap_io mocap_core fmt::fmt)
