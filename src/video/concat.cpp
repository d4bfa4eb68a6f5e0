// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/concat.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "video/ffmpeg_log.h"
#include "video/muxer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

namespace mocap::video {
namespace {

core::Error PartError(const std::string& path, const std::string& what, int code = 0) {
    return FfmpegError(core::ErrorKind::kInput, path, what, code);
}

struct InputCloser {
    void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
using Input = std::unique_ptr<AVFormatContext, InputCloser>;

struct PacketFree {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};

// Opens a part and finds its one video stream.
core::Expected<std::pair<Input, int>> OpenPart(const std::string& path) {
    AVFormatContext* raw = nullptr;
    int rc = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (rc < 0) return PartError(path, "cannot open the video", rc);
    Input input(raw);
    rc = avformat_find_stream_info(raw, nullptr);
    if (rc < 0) return PartError(path, "cannot read the video's streams", rc);
    const int index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index < 0) return PartError(path, "has no video stream (expected a video file)");
    return std::make_pair(std::move(input), index);
}

// The ways a part can differ from the first; empty when it matches.
std::string Mismatch(const AVStream& a, const AVStream& b) {
    const AVCodecParameters& p = *a.codecpar;
    const AVCodecParameters& q = *b.codecpar;
    if (p.codec_id != q.codec_id) {
        return fmt::format("codec {} (expected {})", avcodec_get_name(q.codec_id),
                           avcodec_get_name(p.codec_id));
    }
    if (p.width != q.width || p.height != q.height) {
        return fmt::format("size {}x{} (expected {}x{})", q.width, q.height, p.width, p.height);
    }
    if (p.format != q.format) return "a different pixel format";
    if (av_cmp_q(a.avg_frame_rate, b.avg_frame_rate) != 0) {
        return fmt::format("{:.6g} fps (expected {:.6g})", av_q2d(b.avg_frame_rate),
                           av_q2d(a.avg_frame_rate));
    }
    if (p.extradata_size != q.extradata_size ||
        (p.extradata_size > 0 && std::memcmp(p.extradata, q.extradata, p.extradata_size) != 0)) {
        return "different codec headers (render the parts with the same settings)";
    }
    return {};
}

}  // namespace

core::Expected<ConcatSummary> ConcatVideos(std::span<const std::string> parts,
                                           const std::string& output_path) {
    if (parts.empty()) {
        return core::Error(core::ErrorKind::kUsage, "concat needs at least one part");
    }
    MOCAP_ASSIGN_OR_RETURN(auto first, OpenPart(parts[0]));
    const AVStream& reference = *first.first->streams[first.second];
    AVRational frame_rate = reference.avg_frame_rate;
    if (frame_rate.num <= 0 || frame_rate.den <= 0) {
        frame_rate =
            av_guess_frame_rate(first.first.get(), first.first->streams[first.second], nullptr);
    }
    if (frame_rate.num <= 0 || frame_rate.den <= 0) {
        return PartError(parts[0], "has no frame rate (expected a constant-rate video)");
    }
    MOCAP_ASSIGN_OR_RETURN(auto muxer, Muxer::Open(output_path, parts));
    MOCAP_TRY(muxer->AddStream(*reference.codecpar, av_inv_q(frame_rate), frame_rate));
    MOCAP_TRY(muxer->WriteHeader());
    const AVRational out_base = muxer->stream()->time_base;
    const AVRational frame_base = av_inv_q(frame_rate);

    std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
    ConcatSummary summary;
    std::int64_t offset_frames = 0;  // the first frame number of the current part
    for (std::size_t i = 0; i < parts.size(); ++i) {
        // The first part stays open throughout: `reference` points into it.
        Input later;
        AVFormatContext* input = first.first.get();
        int index = first.second;
        if (i > 0) {
            MOCAP_ASSIGN_OR_RETURN(auto part, OpenPart(parts[i]));
            later = std::move(part.first);
            input = later.get();
            index = part.second;
            if (const std::string why = Mismatch(reference, *input->streams[index]); !why.empty()) {
                return PartError(parts[i], fmt::format("cannot join: {} than {}", why, parts[0]));
            }
        }
        const AVRational in_base = input->streams[index]->time_base;
        // Timestamps in frames: exact even where the container rounds (Matroska keeps ms).
        auto to_frames = [&](std::int64_t ts) {
            return static_cast<std::int64_t>(
                std::llround(av_q2d(in_base) * ts / av_q2d(frame_base)));
        };
        std::int64_t part_end = 0;  // one past the last frame of this part
        for (;;) {
            const int rc = av_read_frame(input, packet.get());
            if (rc == AVERROR_EOF) break;
            if (rc < 0) return PartError(parts[i], "cannot read the video", rc);
            if (packet->stream_index != index) {
                av_packet_unref(packet.get());
                continue;
            }
            if (packet->pts == AV_NOPTS_VALUE) {
                return PartError(parts[i], "has a frame without a timestamp");
            }
            const std::int64_t pts = to_frames(packet->pts) + offset_frames;
            part_end = std::max(part_end, pts + 1 - offset_frames);
            packet->pts = av_rescale_q(pts, frame_base, out_base);
            if (packet->dts != AV_NOPTS_VALUE) {
                const std::int64_t dts = to_frames(packet->dts) + offset_frames;
                packet->dts = av_rescale_q(dts, frame_base, out_base);
            }
            packet->duration = av_rescale_q(1, frame_base, out_base);
            packet->pos = -1;
            MOCAP_TRY(muxer->WritePacket(packet.get()));
            ++summary.frames;
        }
        offset_frames += part_end;
    }
    MOCAP_TRY(muxer->Finish());
    summary.bytes = muxer->bytes_written();
    return summary;
}

}  // namespace mocap::video
