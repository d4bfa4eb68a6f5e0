mocap_module(acclaim
    SOURCES amc_parser.cpp amc_writer.cpp asf_parser.cpp asf_writer.cpp tokenizer.cpp
    DEPS mocap_anim mocap_math mocap_core fmt::fmt)
