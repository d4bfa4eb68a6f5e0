mocap_module(video
    SOURCES ffmpeg_log.cpp muxer.cpp frame_converter.cpp video_sink.cpp concat.cpp picture_reader.cpp
    DEPS mocap_io mocap_core fmt::fmt PkgConfig::FFmpeg)
