// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Muxer: one video file being written through libavformat, safely. The container comes from the
// target's extension (.mp4 .mkv .mov .webm); the bytes go to a temporary file beside the target
// and are renamed onto it only by Finish(), after the trailer is written and the file synced (a
// character device or FIFO, such as a link to /dev/null, receives the finished file's bytes). A
// Muxer destroyed without a successful Finish() removes its temporary file, so a failed or
// interrupted run leaves nothing under the requested name and never touches an existing file.
// Output is bit-exact (AVFMT_FLAG_BITEXACT): the same packets give the same file bytes.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "core/expected.h"
#include "core/file_io.h"

struct AVCodecParameters;
struct AVFormatContext;
struct AVPacket;
struct AVRational;
struct AVStream;

namespace mocap::video {

// The container for a path's extension, or nullopt for anything else.
enum class Container { kMp4, kMkv, kMov, kWebm };
std::optional<Container> ContainerFor(const std::string& path);
const char* ContainerName(Container c);  // libavformat's short name: mp4, matroska, mov, webm

// True when `path` names a video file (one of the containers above).
inline bool IsVideoPath(const std::string& path) { return ContainerFor(path).has_value(); }

// FFmpeg's own description of an error code (av_strerror).
std::string AvErrorText(int code);

class Muxer {
  public:
    // Checks the path (see core::CheckOutputPath; `inputs` may not be overwritten), allocates the
    // container and opens the temporary file. kUsage for an unknown extension, kOutput otherwise.
    static core::Expected<std::unique_ptr<Muxer>> Open(const std::string& path,
                                                       std::span<const std::string> inputs = {});
    ~Muxer();
    Muxer(const Muxer&) = delete;
    Muxer& operator=(const Muxer&) = delete;

    Container container() const { return container_; }
    // True when the container wants codec headers out of band (AV_CODEC_FLAG_GLOBAL_HEADER).
    bool wants_global_header() const;

    // Adds the one video stream; its time base is `time_base` (the muxer may choose a finer
    // one when writing the header: read stream()->time_base after WriteHeader).
    core::Expected<AVStream*> AddStream(const AVCodecParameters& params, AVRational time_base,
                                        AVRational frame_rate);
    // Writes the header (MP4/MOV with +faststart: the index moved to the front at the end).
    core::Expected<void> WriteHeader();
    // Writes one packet (timestamps in the stream's time base). Takes the packet's data.
    core::Expected<void> WritePacket(AVPacket* packet);
    // Writes the trailer, closes, syncs and renames onto the target.
    core::Expected<void> Finish();

    AVStream* stream() const { return stream_; }
    // Bytes written to the file so far.
    std::uint64_t bytes_written() const;
    const std::string& path() const { return path_; }

  private:
    Muxer() = default;
    core::Error Fail(const std::string& what, int code) const;
    void Discard();

    std::string path_;
    core::OutputTarget target_;  // what path_ names
    std::string temp_path_;      // empty once renamed or removed
    Container container_ = Container::kMp4;
    AVFormatContext* format_ = nullptr;  // owned
    AVStream* stream_ = nullptr;         // owned by format_
    bool header_written_ = false;
    std::uint64_t final_bytes_ = 0;
};

}  // namespace mocap::video
