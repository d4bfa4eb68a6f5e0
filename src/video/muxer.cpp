// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/muxer.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/file_io.h"
#include "video/ffmpeg_log.h"

extern "C" {
#include <libavformat/avformat.h>
#include <libavutil/error.h>
}

namespace mocap::video {

std::optional<Container> ContainerFor(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".mp4") return Container::kMp4;
    if (ext == ".mkv") return Container::kMkv;
    if (ext == ".mov") return Container::kMov;
    if (ext == ".webm") return Container::kWebm;
    return std::nullopt;
}

const char* ContainerName(Container c) {
    switch (c) {
        case Container::kMp4:
            return "mp4";
        case Container::kMkv:
            return "matroska";
        case Container::kMov:
            return "mov";
        case Container::kWebm:
            return "webm";
    }
    return "mp4";
}

std::string AvErrorText(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

core::Error Muxer::Fail(const std::string& what, int code) const {
    return FfmpegError(core::ErrorKind::kOutput, path_, what, code);
}

core::Expected<std::unique_ptr<Muxer>> Muxer::Open(const std::string& path,
                                                   std::span<const std::string> inputs) {
    const auto container = ContainerFor(path);
    if (!container) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("output '{}': unknown video format (expected .mp4, .mkv, "
                                       ".mov or .webm)",
                                       path));
    }
    // A regular file is written beside itself and renamed; a device or FIFO (a link to
    // /dev/null, a named pipe) gets the finished file's bytes, so every container works there
    // (MP4's +faststart rewrites the file's start; nothing is streamed while encoding).
    MOCAP_ASSIGN_OR_RETURN(const core::OutputTarget target, core::ResolveOutput(path, inputs));
    std::unique_ptr<Muxer> muxer(new Muxer);
    muxer->path_ = path;
    muxer->target_ = target;
    muxer->container_ = *container;
    const std::string temp = core::StagingPath(target);
    int rc = avformat_alloc_output_context2(&muxer->format_, nullptr, ContainerName(*container),
                                            temp.c_str());
    if (rc < 0 || !muxer->format_) return muxer->Fail("cannot set up the container", rc);
    muxer->format_->flags |= AVFMT_FLAG_BITEXACT;
    rc = avio_open(&muxer->format_->pb, temp.c_str(), AVIO_FLAG_WRITE);
    if (rc < 0) {
        const std::filesystem::path dir = std::filesystem::path(temp).parent_path();
        return muxer->Fail(fmt::format("cannot create a file in '{}'", dir.string()), rc);
    }
    muxer->temp_path_ = temp;
    return muxer;
}

Muxer::~Muxer() { Discard(); }

void Muxer::Discard() {
    if (format_) {
        if (format_->pb) avio_closep(&format_->pb);
        avformat_free_context(format_);
        format_ = nullptr;
        stream_ = nullptr;
    }
    if (!temp_path_.empty()) unlink(temp_path_.c_str());
    temp_path_.clear();
}

bool Muxer::wants_global_header() const {
    return format_ && (format_->oformat->flags & AVFMT_GLOBALHEADER);
}

core::Expected<AVStream*> Muxer::AddStream(const AVCodecParameters& params, AVRational time_base,
                                           AVRational frame_rate) {
    stream_ = avformat_new_stream(format_, nullptr);
    if (!stream_) return Fail("cannot add a video stream", AVERROR(ENOMEM));
    const int rc = avcodec_parameters_copy(stream_->codecpar, &params);
    if (rc < 0) return Fail("cannot copy the codec parameters", rc);
    stream_->codecpar->codec_tag = 0;  // let the container pick its own tag
    stream_->time_base = time_base;
    stream_->avg_frame_rate = frame_rate;
    stream_->r_frame_rate = frame_rate;
    return stream_;
}

core::Expected<void> Muxer::WriteHeader() {
    AVDictionary* options = nullptr;
    if (container_ == Container::kMp4 || container_ == Container::kMov) {
        av_dict_set(&options, "movflags", "+faststart", 0);
    }
    const int rc = avformat_write_header(format_, &options);
    av_dict_free(&options);
    if (rc < 0) return Fail("cannot write the container header", rc);
    header_written_ = true;
    return {};
}

core::Expected<void> Muxer::WritePacket(AVPacket* packet) {
    packet->stream_index = stream_->index;
    const int rc = av_interleaved_write_frame(format_, packet);
    if (rc < 0) return Fail("cannot write video data", rc);
    return {};
}

core::Expected<void> Muxer::Finish() {
    if (!format_ || !header_written_) return Fail("video finished before it was started", 0);
    int rc = av_write_trailer(format_);
    if (rc < 0) return Fail("cannot finish the video file", rc);
    final_bytes_ = static_cast<std::uint64_t>(avio_tell(format_->pb));
    rc = avio_closep(&format_->pb);
    if (rc < 0) return Fail("cannot close the video file", rc);
    std::error_code ec;
    final_bytes_ = std::filesystem::file_size(temp_path_, ec);
    // Synced before the rename (so a crash never leaves a renamed but empty file), or copied into
    // a device or FIFO; the temporary file is gone either way.
    const std::string temp = std::move(temp_path_);
    temp_path_.clear();
    MOCAP_TRY(core::CommitStaged(temp, target_));
    avformat_free_context(format_);
    format_ = nullptr;
    stream_ = nullptr;
    return {};
}

std::uint64_t Muxer::bytes_written() const {
    if (format_ && format_->pb) return static_cast<std::uint64_t>(avio_tell(format_->pb));
    return final_bytes_;
}

}  // namespace mocap::video
