// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "write_video.h"

#include <cstring>
#include <memory>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
}

namespace mocap::testing {
namespace {

struct CodecFree {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FormatFree {
    void operator()(AVFormatContext* f) const {
        if (f->pb) avio_closep(&f->pb);
        avformat_free_context(f);
    }
};
struct FrameFree {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFree {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};

// Sends `frame` (nullptr: flush) and writes the packets that come out.
bool Encode(AVCodecContext* codec, AVFormatContext* format, AVStream* stream, AVFrame* frame) {
    if (avcodec_send_frame(codec, frame) < 0) return false;
    std::unique_ptr<AVPacket, PacketFree> packet(av_packet_alloc());
    for (;;) {
        const int rc = avcodec_receive_packet(codec, packet.get());
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return true;
        if (rc < 0) return false;
        av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
        packet->stream_index = stream->index;
        if (av_interleaved_write_frame(format, packet.get()) < 0) return false;
    }
}

}  // namespace

std::string WriteLosslessVideo(const std::string& path, const std::vector<core::Image>& frames,
                               const std::vector<std::int64_t>& pts_ms, int fps) {
    if (frames.empty() || frames.size() != pts_ms.size()) return "frames and times differ";
    AVFormatContext* raw = nullptr;
    if (avformat_alloc_output_context2(&raw, nullptr, "matroska", path.c_str()) < 0) {
        return "no matroska muxer";
    }
    std::unique_ptr<AVFormatContext, FormatFree> format(raw);
    const AVCodec* png = avcodec_find_encoder(AV_CODEC_ID_PNG);
    std::unique_ptr<AVCodecContext, CodecFree> codec(avcodec_alloc_context3(png));
    codec->width = frames[0].width();
    codec->height = frames[0].height();
    codec->pix_fmt = AV_PIX_FMT_RGBA;
    codec->time_base = AVRational{1, 1000};
    codec->framerate = AVRational{fps, 1};
    if (avcodec_open2(codec.get(), png, nullptr) < 0) return "cannot open the PNG encoder";
    AVStream* stream = avformat_new_stream(format.get(), nullptr);
    avcodec_parameters_from_context(stream->codecpar, codec.get());
    stream->time_base = AVRational{1, 1000};
    stream->avg_frame_rate = AVRational{fps, 1};
    if (avio_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE) < 0) return "cannot open " + path;
    if (avformat_write_header(format.get(), nullptr) < 0) return "cannot write the header";
    std::unique_ptr<AVFrame, FrameFree> frame(av_frame_alloc());
    frame->format = AV_PIX_FMT_RGBA;
    frame->width = codec->width;
    frame->height = codec->height;
    if (av_frame_get_buffer(frame.get(), 0) < 0) return "cannot allocate a frame";
    for (std::size_t i = 0; i < frames.size(); ++i) {
        if (av_frame_make_writable(frame.get()) < 0) return "frame not writable";
        const core::ImageView view = frames[i].view();
        for (int y = 0; y < view.height; ++y) {
            std::memcpy(frame->data[0] + static_cast<std::ptrdiff_t>(y) * frame->linesize[0],
                        view.row(y), static_cast<std::size_t>(view.width) * 4);
        }
        frame->pts = pts_ms[i];
        if (!Encode(codec.get(), format.get(), stream, frame.get())) return "cannot encode";
    }
    if (!Encode(codec.get(), format.get(), stream, nullptr)) return "cannot flush";
    if (av_write_trailer(format.get()) < 0) return "cannot write the trailer";
    return "";
}

}  // namespace mocap::testing
