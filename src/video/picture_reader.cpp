// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/picture_reader.h"

#include <fmt/format.h>

#include <cstring>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include "core/file_io.h"
#include "video/ffmpeg_log.h"

namespace mocap::video {

bool IsImageDemuxer(const AVInputFormat& format) {
    const std::string_view name = format.name ? format.name : "";
    return name == "image2" || name == "apng" ||
           (name.size() > 5 && name.substr(name.size() - 5) == "_pipe");
}

struct PictureReader::State {
    std::string path;
    AVFormatContext* format = nullptr;
    AVCodecContext* codec = nullptr;
    AVPacket* packet = nullptr;
    AVFrame* frame = nullptr;
    int stream = -1;
    bool video = false;
    bool draining = false;  // the file is read to its end; the decoder is being flushed
    bool done = false;

    ~State() {
        av_frame_free(&frame);
        av_packet_free(&packet);
        avcodec_free_context(&codec);
        avformat_close_input(&format);
    }
    core::Error Fail(const std::string& what, int code = 0) const {
        return FfmpegError(core::ErrorKind::kInput, path, what, code);
    }
};

namespace {

core::Expected<void> CheckPictureSize(const std::string& path, int width, int height) {
    if (width <= 0 || height <= 0) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           "has pictures that cannot be read (cut short or damaged?)");
    }
    if (width > kMaxPictureSide || height > kMaxPictureSide ||
        static_cast<long long>(width) * height > kMaxPicturePixels) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("pictures are {}x{} (expected at most {} pixels per side "
                                       "and {} in all)",
                                       width, height, kMaxPictureSide, kMaxPicturePixels));
    }
    return {};
}

core::Expected<void> OpenStream(PictureReader::State& s) {
    MOCAP_TRY(core::CheckInputFile(s.path, "an image or video file"));
    int rc = avformat_open_input(&s.format, s.path.c_str(), nullptr, nullptr);
    if (rc < 0) return s.Fail("cannot open", rc);
    s.video = !IsImageDemuxer(*s.format->iformat);
    rc = avformat_find_stream_info(s.format, nullptr);
    if (rc < 0) return s.Fail("cannot read the streams", rc);
    s.stream = av_find_best_stream(s.format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (s.stream < 0) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{s.path, 0, 0},
                           "has no picture (expected an image or a video file)");
    }
    const AVCodecParameters& par = *s.format->streams[s.stream]->codecpar;
    MOCAP_TRY(CheckPictureSize(s.path, par.width, par.height));
    const AVCodec* decoder = avcodec_find_decoder(par.codec_id);
    if (!decoder) {
        return core::Error(
            core::ErrorKind::kInput, core::FileLoc{s.path, 0, 0},
            fmt::format("this FFmpeg cannot decode {}", avcodec_get_name(par.codec_id)));
    }
    s.codec = avcodec_alloc_context3(decoder);
    s.packet = av_packet_alloc();
    s.frame = av_frame_alloc();
    if (!s.codec || !s.packet || !s.frame) return s.Fail("out of memory");
    rc = avcodec_parameters_to_context(s.codec, &par);
    if (rc < 0) return s.Fail("cannot set up the decoder", rc);
    s.codec->thread_count = 0;  // FFmpeg's choice: frame threads keep the output order
    rc = avcodec_open2(s.codec, decoder, nullptr);
    if (rc < 0) return s.Fail("cannot open the decoder", rc);
    return {};
}

}  // namespace

PictureReader::PictureReader(std::unique_ptr<State> state) : state_(std::move(state)) {}
PictureReader::~PictureReader() = default;

core::Expected<std::unique_ptr<PictureReader>> PictureReader::Open(const std::string& path) {
    auto state = std::make_unique<State>();
    state->path = path;
    MOCAP_TRY(OpenStream(*state));
    return std::unique_ptr<PictureReader>(new PictureReader(std::move(state)));
}

core::Expected<const AVFrame*> PictureReader::Next() {
    State& s = *state_;
    av_frame_unref(s.frame);
    while (!s.done) {
        const int got = avcodec_receive_frame(s.codec, s.frame);
        if (got == 0) {
            MOCAP_TRY(CheckPictureSize(s.path, s.frame->width, s.frame->height));
            return s.frame;
        }
        if (got == AVERROR_EOF) break;
        if (got != AVERROR(EAGAIN)) return s.Fail("cannot decode a picture", got);
        if (s.draining) break;
        const int rc = av_read_frame(s.format, s.packet);
        if (rc == AVERROR_EOF) {
            s.draining = true;
            avcodec_send_packet(s.codec, nullptr);
            continue;
        }
        if (rc < 0) return s.Fail("cannot read", rc);
        int sent = 0;
        if (s.packet->stream_index == s.stream) sent = avcodec_send_packet(s.codec, s.packet);
        av_packet_unref(s.packet);
        if (sent < 0 && sent != AVERROR(EAGAIN)) return s.Fail("cannot decode a picture", sent);
    }
    s.done = true;
    return static_cast<const AVFrame*>(nullptr);
}

double PictureReader::TimeOf(const AVFrame& frame) const {
    const AVStream& stream = *state_->format->streams[state_->stream];
    std::int64_t pts = frame.best_effort_timestamp;
    if (pts == AV_NOPTS_VALUE) return 0;
    if (stream.start_time != AV_NOPTS_VALUE) pts -= stream.start_time;
    return pts * av_q2d(stream.time_base);
}

bool PictureReader::is_video() const { return state_->video; }
double PictureReader::frame_rate() const {
    return state_->video ? av_q2d(state_->format->streams[state_->stream]->avg_frame_rate) : 0;
}
int PictureReader::width() const { return state_->codec->width; }
int PictureReader::height() const { return state_->codec->height; }
const std::string& PictureReader::path() const { return state_->path; }

core::Expected<core::Image> ToRgba(const AVFrame& frame) {
    const auto format = static_cast<AVPixelFormat>(frame.format);
    SwsContext* sws = sws_getContext(
        frame.width, frame.height, format, frame.width, frame.height, AV_PIX_FMT_RGBA,
        SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr, nullptr, nullptr);
    if (!sws) {
        const char* name = av_get_pix_fmt_name(format);
        return core::Error(core::ErrorKind::kInput,
                           fmt::format("cannot convert {} pictures to RGBA", name ? name : "?"));
    }
    const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(format);
    if (desc && (desc->flags & AV_PIX_FMT_FLAG_RGB) == 0) {
        const int* matrix = sws_getCoefficients(
            frame.colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_DEFAULT);
        sws_setColorspaceDetails(sws, matrix, frame.color_range == AVCOL_RANGE_JPEG, matrix, 1, 0,
                                 1 << 16, 1 << 16);
    }
    core::Image image(frame.width, frame.height);
    std::uint8_t* dst[1] = {image.data()};
    const int stride[1] = {frame.width * 4};
    sws_scale(sws, frame.data, frame.linesize, 0, frame.height, dst, stride);
    sws_freeContext(sws);
    return image;
}

void AvFrameDeleter::operator()(AVFrame* frame) const { av_frame_free(&frame); }

core::Expected<OwnedFrame> FrameOfRgba(const core::ImageView& image) {
    OwnedFrame frame(av_frame_alloc());
    if (!frame)
        return FfmpegError(core::ErrorKind::kInternal, "", "av_frame_alloc", AVERROR(ENOMEM));
    frame->format = AV_PIX_FMT_RGBA;
    frame->width = image.width;
    frame->height = image.height;
    const int rc = av_frame_get_buffer(frame.get(), 0);
    if (rc < 0) return FfmpegError(core::ErrorKind::kInternal, "", "av_frame_get_buffer", rc);
    for (int y = 0; y < image.height; ++y) {
        std::memcpy(frame->data[0] + static_cast<std::ptrdiff_t>(y) * frame->linesize[0],
                    image.row(y), static_cast<std::size_t>(image.width) * 4);
    }
    return frame;
}

}  // namespace mocap::video
