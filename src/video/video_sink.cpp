// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/video_sink.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <thread>

#include "video/ffmpeg_log.h"
#include "video/muxer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

namespace mocap::video {
namespace {

constexpr std::array<const char*, 9> kPresets = {
    "ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"};

constexpr int kMaxCrfH264 = 51;
constexpr double kMaxFps = 1000.0;

core::Error UsageError(std::string message) {
    return core::Error(core::ErrorKind::kUsage, std::move(message));
}

core::Error UsageError(const std::string& path, const std::string& what) {
    return UsageError(fmt::format("output '{}': {}", path, what));
}

}  // namespace

bool IsVp9Path(std::string_view path) {
    return ContainerFor(std::string(path)) == Container::kWebm;
}

core::Expected<void> CheckCrf(int crf, bool vp9) {
    const int max_crf = vp9 ? kMaxCrf : kMaxCrfH264;
    if (crf < 0 || crf > max_crf) {
        return UsageError(
            fmt::format("crf {} is outside 0..{} for {}", crf, max_crf, vp9 ? "VP9" : "H.264"));
    }
    return {};
}

core::Expected<void> CheckPreset(std::string_view preset) {
    if (std::find(kPresets.begin(), kPresets.end(), preset) != kPresets.end()) return {};
    std::string names;
    for (std::size_t i = 0; i < kPresets.size(); ++i) {
        names += i == 0 ? "" : i + 1 == kPresets.size() ? " or " : ", ";
        names += kPresets[i];
    }
    return UsageError(fmt::format("preset {} is unknown (expected {})", preset, names));
}

core::Expected<void> CheckLossless(bool lossless, std::string_view path) {
    if (lossless && ContainerFor(std::string(path)) != Container::kMkv) {
        return UsageError("lossless writes FFV1, which needs a .mkv file");
    }
    return {};
}

core::Expected<void> VideoSettings::Validate(std::string_view path) const {
    if (!(fps > 0 && fps <= kMaxFps)) {
        return UsageError(
            fmt::format("frame rate {} fps is outside 0..{:g} (expected 0 < fps <= {:g})", fps,
                        kMaxFps, kMaxFps));
    }
    MOCAP_TRY(CheckLossless(lossless, path));
    if (width < 1 || height < 1) {
        return UsageError(fmt::format(
            "video size {}x{} is empty (expected at least 1 pixel per side)", width, height));
    }
    if (!lossless) {
        const bool vp9 = IsVp9Path(path);
        if (width % 2 != 0 || height % 2 != 0) {
            return UsageError(
                fmt::format("{}x{}: {} yuv420p needs an even width and height (or lossless "
                            "FFV1 in .mkv)",
                            width, height, vp9 ? "libvpx-vp9" : "libx264"));
        }
        MOCAP_TRY(CheckCrf(crf, vp9));
        MOCAP_TRY(CheckPreset(preset));
    }
    if (gop_frames < 0 || gop_frames > kMaxGopFrames) {
        return UsageError(
            fmt::format("gop {} frames is outside 0..{} (expected frames per key frame; 0 = 2 s "
                        "of video)",
                        gop_frames, kMaxGopFrames));
    }
    if (threads < 0 || threads > kMaxEncoderThreads) {
        return UsageError(
            fmt::format("encoder threads {} is outside 0..{} (expected 0 = half the cores, or "
                        "a count)",
                        threads, kMaxEncoderThreads));
    }
    return {};
}

struct VideoSink::State {
    VideoSettings settings;
    std::string path;
    std::string codec_name;
    AVPixelFormat pixel_format = AV_PIX_FMT_YUV420P;
    std::unique_ptr<Muxer> muxer;
    AVCodecContext* codec = nullptr;
    SwsContext* scaler = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    std::int64_t next_pts = 0;  // in 1/fps: frame k at k / fps
    AVRational codec_time_base{1, 30};
    bool finished = false;

    ~State() {
        av_packet_free(&packet);
        av_frame_free(&frame);
        sws_freeContext(scaler);
        avcodec_free_context(&codec);
    }

    core::Error Fail(const std::string& what, int code) const {
        return FfmpegError(core::ErrorKind::kOutput, path, what, code);
    }
};

VideoSink::VideoSink(std::unique_ptr<State> state) : state_(std::move(state)) {}
VideoSink::~VideoSink() = default;

core::Expected<std::unique_ptr<VideoSink>> VideoSink::Open(const std::string& path,
                                                           const VideoSettings& settings,
                                                           std::span<const std::string> inputs) {
    const auto container = ContainerFor(path);
    if (!container) {
        return UsageError(path, "unknown video format (expected .mp4, .mkv, .mov or .webm)");
    }
    if (auto valid = settings.Validate(path); !valid) {
        return UsageError(path, valid.error().message());
    }
    auto state = std::make_unique<State>();
    state->settings = settings;
    state->path = path;
    if (settings.lossless) {
        state->codec_name = "ffv1";
        state->pixel_format = AV_PIX_FMT_0RGB32;  // BGR0 bytes on little-endian machines
    } else {
        state->codec_name = *container == Container::kWebm ? "libvpx-vp9" : "libx264";
    }
    const AVCodec* codec = avcodec_find_encoder_by_name(state->codec_name.c_str());
    if (!codec) {
        return state->Fail(fmt::format("this FFmpeg has no {} encoder (install libavcodec59 "
                                       "from Debian, which includes it)",
                                       state->codec_name),
                           0);
    }

    MOCAP_ASSIGN_OR_RETURN(state->muxer, Muxer::Open(path, inputs));

    const AVRational frame_rate = av_d2q(settings.fps, 1000000);
    state->codec_time_base = av_inv_q(frame_rate);
    AVCodecContext* cc = avcodec_alloc_context3(codec);
    if (!cc) return state->Fail("cannot allocate the encoder", AVERROR(ENOMEM));
    state->codec = cc;
    cc->width = settings.width;
    cc->height = settings.height;
    cc->time_base = state->codec_time_base;
    cc->framerate = frame_rate;
    cc->pix_fmt = state->pixel_format;
    // Auto: half the cores, since the renderer (llvmpipe) works on the others at the same time.
    // Measured on 2 cores at 720p: 1 thread gives the same end-to-end fps as x264's own choice
    // (3 frame threads) with 30 MB less memory. x264's bytes depend on the thread count.
    state->settings.threads =
        settings.threads > 0
            ? settings.threads
            : std::max(1, static_cast<int>(std::thread::hardware_concurrency() / 2));
    cc->thread_count = state->settings.threads;
    const int gop = settings.gop_frames > 0
                        ? settings.gop_frames
                        : std::max(1, static_cast<int>(std::lround(2.0 * settings.fps)));
    cc->gop_size = settings.lossless ? 1 : gop;
    if (settings.lossless) {
        cc->color_primaries = AVCOL_PRI_BT709;
        cc->color_trc = AVCOL_TRC_IEC61966_2_1;  // sRGB
        cc->colorspace = AVCOL_SPC_RGB;
        cc->color_range = AVCOL_RANGE_JPEG;
    } else {
        cc->color_primaries = AVCOL_PRI_BT709;
        cc->color_trc = AVCOL_TRC_BT709;
        cc->colorspace = AVCOL_SPC_BT709;
        cc->color_range = AVCOL_RANGE_MPEG;
    }
    if (state->muxer->wants_global_header()) cc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

    AVDictionary* options = nullptr;
    if (state->codec_name == "libx264") {
        av_dict_set(&options, "preset", settings.preset.c_str(), 0);
        av_dict_set_int(&options, "crf", settings.crf, 0);
        // Closed GOPs (x264's default, stated) so --frames parts join without re-encoding.
        av_dict_set(&options, "x264-params", "open-gop=0", 0);
    } else if (state->codec_name == "libvpx-vp9") {
        const auto index =
            std::find(kPresets.begin(), kPresets.end(), settings.preset) - kPresets.begin();
        const int cpu_used = std::clamp(8 - static_cast<int>(index), 0, 8);
        cc->bit_rate = 0;  // constant quality
        av_dict_set_int(&options, "crf", settings.crf, 0);
        av_dict_set_int(&options, "cpu-used", cpu_used, 0);
        av_dict_set(&options, "deadline", cpu_used >= 5 ? "realtime" : "good", 0);
        av_dict_set_int(&options, "row-mt", 1, 0);
    } else {
        av_dict_set_int(&options, "level", 3, 0);
        av_dict_set_int(&options, "slicecrc", 1, 0);
    }
    int rc = avcodec_open2(cc, codec, &options);
    av_dict_free(&options);
    if (rc < 0) return state->Fail(fmt::format("cannot open the {} encoder", codec->name), rc);

    AVCodecParameters* params = avcodec_parameters_alloc();
    rc = params ? avcodec_parameters_from_context(params, cc) : AVERROR(ENOMEM);
    if (rc >= 0) {
        auto stream = state->muxer->AddStream(*params, cc->time_base, frame_rate);
        avcodec_parameters_free(&params);
        if (!stream) return stream.error();
    } else {
        avcodec_parameters_free(&params);
        return state->Fail("cannot read the encoder parameters", rc);
    }
    MOCAP_TRY(state->muxer->WriteHeader());

    state->scaler = sws_getContext(settings.width, settings.height, AV_PIX_FMT_RGBA, settings.width,
                                   settings.height, state->pixel_format,
                                   SWS_BILINEAR | SWS_ACCURATE_RND, nullptr, nullptr, nullptr);
    if (!state->scaler) return state->Fail("cannot set up the colour conversion", 0);
    if (!settings.lossless) {
        // sRGB RGB in (full range) to BT.709 Y'CbCr, limited range.
        const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(state->scaler, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    }
    state->frame = av_frame_alloc();
    state->packet = av_packet_alloc();
    if (!state->frame || !state->packet) return state->Fail("out of memory", AVERROR(ENOMEM));
    state->frame->format = state->pixel_format;
    state->frame->width = settings.width;
    state->frame->height = settings.height;
    state->frame->color_primaries = cc->color_primaries;
    state->frame->color_trc = cc->color_trc;
    state->frame->colorspace = cc->colorspace;
    state->frame->color_range = cc->color_range;
    rc = av_frame_get_buffer(state->frame, 0);
    if (rc < 0) return state->Fail("cannot allocate a video frame", rc);
    return std::unique_ptr<VideoSink>(new VideoSink(std::move(state)));
}

core::Expected<void> VideoSink::Drain(bool flushing) {
    State& s = *state_;
    for (;;) {
        const int rc = avcodec_receive_packet(s.codec, s.packet);
        if (rc == AVERROR(EAGAIN) || (flushing && rc == AVERROR_EOF)) return {};
        if (rc < 0) return s.Fail(fmt::format("{} encoding failed", s.codec_name), rc);
        av_packet_rescale_ts(s.packet, s.codec->time_base, s.muxer->stream()->time_base);
        auto written = s.muxer->WritePacket(s.packet);
        av_packet_unref(s.packet);
        if (!written) return written;
    }
}

core::Expected<void> VideoSink::Write(const io::Frame& frame) {
    State& s = *state_;
    const core::ImageView& image = frame.rgba;
    if (image.width != s.settings.width || image.height != s.settings.height || !image.pixels) {
        return core::Error(core::ErrorKind::kInternal,
                           fmt::format("video frame is {}x{}, the stream {}x{}", image.width,
                                       image.height, s.settings.width, s.settings.height));
    }
    int rc = av_frame_make_writable(s.frame);
    if (rc < 0) return s.Fail("cannot reuse the video frame", rc);
    const std::uint8_t* planes[1] = {image.pixels};
    const int strides[1] = {image.stride};
    sws_scale(s.scaler, planes, strides, 0, image.height, s.frame->data, s.frame->linesize);
    s.frame->pts = s.next_pts++;
    rc = avcodec_send_frame(s.codec, s.frame);
    if (rc < 0) return s.Fail(fmt::format("{} encoding failed", s.codec_name), rc);
    return Drain(false);
}

core::Expected<void> VideoSink::Finish() {
    State& s = *state_;
    if (s.finished) return {};
    const int rc = avcodec_send_frame(s.codec, nullptr);
    if (rc < 0) return s.Fail(fmt::format("{} encoding failed", s.codec_name), rc);
    MOCAP_TRY(Drain(true));
    MOCAP_TRY(s.muxer->Finish());
    s.finished = true;
    return {};
}

std::uint64_t VideoSink::bytes_written() const { return state_->muxer->bytes_written(); }

std::string VideoSink::Describe() const {
    const State& s = *state_;
    const VideoSettings& v = s.settings;
    std::string codec;
    if (v.lossless) {
        codec = "ffv1 lossless bgr0 (sRGB), every frame a key frame";
    } else {
        codec = fmt::format("{} crf {} preset {} gop {} closed, yuv420p bt709 limited range",
                            s.codec_name, v.crf, v.preset, s.codec->gop_size);
    }
    const Container c = s.muxer->container();
    return fmt::format("video: {} {}x{} @ {} fps, {}{}, {} encoder thread{}", ContainerName(c),
                       v.width, v.height, v.fps, codec,
                       (c == Container::kMp4 || c == Container::kMov) ? ", +faststart" : "",
                       v.threads, v.threads == 1 ? "" : "s");
}

}  // namespace mocap::video
