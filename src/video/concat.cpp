// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/concat.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string_view>

#include "core/file_io.h"
#include "video/ffmpeg_log.h"
#include "video/muxer.h"
#include "video/picture_reader.h"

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

struct DecoderFree {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFree {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};

// Opens a part (a regular file, checked first: never a FIFO or a device) and finds its one video
// stream, which must be a real video (a video codec in a video container, not a still image).
core::Expected<std::pair<Input, int>> OpenPart(const std::string& path) {
    if (auto checked = core::CheckInputFile(path, "a video file"); !checked) {
        // "cannot open: No such file ..." reads "cannot open the video: No such file ...", as
        // FFmpeg's own failures do; "is a FIFO (expected a video file)" stays.
        const std::string& message = checked.error().message();
        constexpr std::string_view kOpen = "cannot open: ";
        if (message.compare(0, kOpen.size(), kOpen) != 0) return checked.error();
        return PartError(path, "cannot open the video: " + message.substr(kOpen.size()));
    }
    AVFormatContext* raw = nullptr;
    int rc = avformat_open_input(&raw, path.c_str(), nullptr, nullptr);
    if (rc < 0) return PartError(path, "cannot open the video", rc);
    Input input(raw);
    if (IsImageDemuxer(*raw->iformat)) {
        return PartError(path, fmt::format("is an image ({}), not a video (expected a video file "
                                           "such as .mp4, .mkv, .mov or .webm)",
                                           raw->iformat->name));
    }
    rc = avformat_find_stream_info(raw, nullptr);
    if (rc < 0) return PartError(path, "cannot read the video's streams", rc);
    const int index = av_find_best_stream(raw, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index < 0) return PartError(path, "has no video stream (expected a video file)");
    const AVStream& stream = *raw->streams[index];
    if (stream.codecpar->format < 0 || stream.codecpar->width <= 0) {
        (void)TakeLastFfmpegMessage();  // "Could not find codec parameters ...", two lines
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           "has a video stream whose frames cannot be read (cut short or "
                           "damaged?)");
    }
    if ((stream.disposition & AV_DISPOSITION_ATTACHED_PIC) != 0) {
        return PartError(path, "has only a cover picture, no video stream (expected a video file)");
    }
    return std::make_pair(std::move(input), index);
}

// Decodes a part's packets as they are copied, so a part that is cut short or damaged is found
// (a packet that does not decode, fewer frames than the container claims), not joined silently.
class PartCheck {
  public:
    static core::Expected<PartCheck> Open(const std::string& path, const AVStream& stream) {
        PartCheck check;
        check.path_ = &path;
        const AVCodec* decoder = avcodec_find_decoder(stream.codecpar->codec_id);
        if (!decoder) {
            return PartError(path, fmt::format("this FFmpeg cannot decode {} (expected a video "
                                               "made by mocap-render)",
                                               avcodec_get_name(stream.codecpar->codec_id)));
        }
        check.decoder_.reset(avcodec_alloc_context3(decoder));
        check.frame_.reset(av_frame_alloc());
        if (!check.decoder_ || !check.frame_) {
            return PartError(path, "cannot allocate the decoder", AVERROR(ENOMEM));
        }
        int rc = avcodec_parameters_to_context(check.decoder_.get(), stream.codecpar);
        if (rc < 0) return PartError(path, "cannot set up the decoder", rc);
        check.decoder_->thread_count = 1;
        check.decoder_->err_recognition |= AV_EF_EXPLODE | AV_EF_CRCCHECK;
        rc = avcodec_open2(check.decoder_.get(), decoder, nullptr);
        if (rc < 0) return PartError(path, "cannot open the decoder", rc);
        return check;
    }

    // Decodes `packet` (nullptr: flushes at the end of the part).
    core::Expected<void> Decode(const AVPacket* packet, std::int64_t frame) {
        if (packet && (packet->flags & AV_PKT_FLAG_CORRUPT) != 0) {
            return PartError(*path_, fmt::format("frame {} is damaged or cut short", frame));
        }
        int rc = avcodec_send_packet(decoder_.get(), packet);
        if (rc < 0 && rc != AVERROR_EOF) {
            return PartError(*path_,
                             fmt::format("frame {} does not decode (damaged or cut "
                                         "short?)",
                                         frame),
                             rc);
        }
        for (;;) {
            rc = avcodec_receive_frame(decoder_.get(), frame_.get());
            if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return {};
            if (rc < 0) {
                return PartError(
                    *path_,
                    fmt::format("frame {} does not decode (damaged or cut short?)", decoded_), rc);
            }
            const bool corrupt =
                (frame_->flags & AV_FRAME_FLAG_CORRUPT) != 0 || frame_->decode_error_flags != 0;
            av_frame_unref(frame_.get());
            if (corrupt) {
                return PartError(*path_, fmt::format("frame {} decodes with errors (damaged or cut "
                                                     "short?)",
                                                     decoded_));
            }
            ++decoded_;
        }
    }

    std::int64_t decoded() const { return decoded_; }

  private:
    PartCheck() = default;
    const std::string* path_ = nullptr;
    std::unique_ptr<AVCodecContext, DecoderFree> decoder_;
    std::unique_ptr<AVFrame, FrameFree> frame_;
    std::int64_t decoded_ = 0;
};

// The frames a part's container claims: its frame count where it keeps one (MP4, MOV), else its
// duration in frames (Matroska, WebM); -1 when it claims neither.
std::int64_t ClaimedFrames(const AVFormatContext& input, const AVStream& stream,
                           AVRational frame_base) {
    if (stream.nb_frames > 0) return stream.nb_frames;
    if (stream.duration > 0 && stream.duration != AV_NOPTS_VALUE) {
        return std::llround(av_q2d(stream.time_base) * stream.duration / av_q2d(frame_base));
    }
    if (input.duration > 0 && input.duration != AV_NOPTS_VALUE) {
        return std::llround(static_cast<double>(input.duration) / AV_TIME_BASE /
                            av_q2d(frame_base));
    }
    return -1;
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
        std::int64_t packets = 0;
        MOCAP_ASSIGN_OR_RETURN(PartCheck check, PartCheck::Open(parts[i], *input->streams[index]));
        for (;;) {
            const int rc = av_read_frame(input, packet.get());
            if (rc == AVERROR_EOF) break;
            if (rc < 0) {
                return PartError(parts[i],
                                 fmt::format("cannot read the video after {} frames (damaged or "
                                             "cut short?)",
                                             packets),
                                 rc);
            }
            if (packet->stream_index != index) {
                av_packet_unref(packet.get());
                continue;
            }
            if (packet->pts == AV_NOPTS_VALUE) {
                return PartError(parts[i], "has a frame without a timestamp");
            }
            MOCAP_TRY(check.Decode(packet.get(), packets));
            ++packets;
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
        MOCAP_TRY(check.Decode(nullptr, packets));
        const std::int64_t claimed = ClaimedFrames(*input, *input->streams[index], frame_base);
        if (check.decoded() != packets) {
            return PartError(parts[i], fmt::format("{} of its {} frames decode (cut short or "
                                                   "damaged?)",
                                                   check.decoded(), packets));
        }
        if (claimed >= 0 && (packets != claimed || part_end != claimed)) {
            return PartError(parts[i],
                             fmt::format("holds {} frames lasting {} frames, but its container "
                                         "claims {} (cut short or damaged?)",
                                         packets, part_end, claimed));
        }
        offset_frames += part_end;
    }
    MOCAP_TRY(muxer->Finish());
    summary.bytes = muxer->bytes_written();
    return summary;
}

}  // namespace mocap::video
