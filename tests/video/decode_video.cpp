// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "decode_video.h"

#include <cmath>
#include <cstring>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace mocap::testing {

DecodedVideo DecodeVideo(const std::string& path, bool keep_frames) {
    DecodedVideo v;
    AVFormatContext* format = nullptr;
    if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
        v.error = "cannot open " + path;
        return v;
    }
    avformat_find_stream_info(format, nullptr);
    const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index < 0) {
        avformat_close_input(&format);
        v.error = "no video stream";
        return v;
    }
    AVStream* stream = format->streams[index];
    const AVCodecParameters* par = stream->codecpar;
    v.container = format->iformat->name;
    v.codec = avcodec_get_name(par->codec_id);
    const char* pix = av_get_pix_fmt_name(static_cast<AVPixelFormat>(par->format));
    v.pixel_format = pix ? pix : "?";
    v.primaries = av_color_primaries_name(par->color_primaries);
    v.transfer = av_color_transfer_name(par->color_trc);
    v.matrix = av_color_space_name(par->color_space);
    v.range = av_color_range_name(par->color_range);
    v.width = par->width;
    v.height = par->height;
    v.frame_rate = av_q2d(stream->avg_frame_rate);
    // The stream's own duration where the container keeps one (MP4: exact in the track's
    // timescale; the movie header rounds to ms), else the container's.
    if (stream->duration > 0 && stream->duration != AV_NOPTS_VALUE) {
        v.duration_s = stream->duration * av_q2d(stream->time_base);
    } else if (format->duration > 0) {
        v.duration_s = format->duration / double(AV_TIME_BASE);
    }

    const AVCodec* decoder = avcodec_find_decoder(par->codec_id);
    AVCodecContext* ctx = avcodec_alloc_context3(decoder);
    avcodec_parameters_to_context(ctx, par);
    ctx->thread_count = 1;
    if (avcodec_open2(ctx, decoder, nullptr) < 0) {
        v.error = "cannot open the decoder";
    }
    AVPacket* packet = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    SwsContext* sws = nullptr;
    auto receive = [&] {
        while (avcodec_receive_frame(ctx, frame) == 0) {
            v.pts_s.push_back(frame->best_effort_timestamp * av_q2d(stream->time_base));
            v.key_frame.push_back(frame->key_frame != 0);
            if (keep_frames) {
                sws = sws_getCachedContext(sws, frame->width, frame->height,
                                           static_cast<AVPixelFormat>(frame->format), frame->width,
                                           frame->height, AV_PIX_FMT_RGBA,
                                           SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT,
                                           nullptr, nullptr, nullptr);
                const bool rgb = frame->colorspace == AVCOL_SPC_RGB;
                if (!rgb) {
                    const int* m = sws_getCoefficients(
                        frame->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT);
                    sws_setColorspaceDetails(sws, m, frame->color_range == AVCOL_RANGE_JPEG, m, 1,
                                             0, 1 << 16, 1 << 16);
                }
                core::Image image(frame->width, frame->height);
                std::uint8_t* dst[1] = {image.data()};
                const int stride[1] = {frame->width * 4};
                sws_scale(sws, frame->data, frame->linesize, 0, frame->height, dst, stride);
                v.frames.push_back(std::move(image));
            }
            av_frame_unref(frame);
        }
    };
    while (v.error.empty() && av_read_frame(format, packet) >= 0) {
        if (packet->stream_index == index && avcodec_send_packet(ctx, packet) < 0) {
            v.error = "decoding failed";
        }
        av_packet_unref(packet);
        receive();
    }
    avcodec_send_packet(ctx, nullptr);
    receive();
    sws_freeContext(sws);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&ctx);
    avformat_close_input(&format);
    return v;
}

::testing::AssertionResult IsBt709Yuv420pLimited(const DecodedVideo& v) {
    if (v.pixel_format == "yuv420p" && v.primaries == "bt709" && v.transfer == "bt709" &&
        v.matrix == "bt709" && v.range == "tv") {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << v.pixel_format << " primaries " << v.primaries << ", transfer " << v.transfer
           << ", matrix " << v.matrix << ", range " << v.range;
}

bool SameRgb(const core::Image& a, const core::Image& b) {
    if (a.width() != b.width() || a.height() != b.height()) return false;
    for (std::size_t i = 0; i < a.size_bytes(); ++i) {
        if (i % 4 != 3 && a.data()[i] != b.data()[i]) return false;
    }
    return true;
}

double Psnr(const core::Image& a, const core::Image& b) {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size_bytes(); ++i) {
        if (i % 4 == 3) continue;
        const double d = double(a.data()[i]) - double(b.data()[i]);
        sum += d * d;
        ++n;
    }
    if (sum == 0) return INFINITY;
    return 10 * std::log10(255.0 * 255.0 / (sum / n));
}

}  // namespace mocap::testing
