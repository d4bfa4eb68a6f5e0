// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/video_sink.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/cpu_time.h"
#include "core/usable_cores.h"
#include "video/ffmpeg_log.h"
#include "video/frame_converter.h"
#include "video/muxer.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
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

// The encoder for the file: FFV1 when lossless, else VP9 in .webm and H.264 in the others.
std::string CodecNameFor(const VideoSettings& settings, Container container) {
    if (settings.lossless) return "ffv1";
    return container == Container::kWebm ? "libvpx-vp9" : "libx264";
}

// The encoder's input (and the scaler's output) pixel format.
AVPixelFormat PixelFormatFor(const VideoSettings& settings) {
    return settings.lossless ? AV_PIX_FMT_0RGB32  // BGR0 bytes on little-endian machines
                             : AV_PIX_FMT_YUV420P;
}

// The encoder thread count: settings.threads, or for 0 (auto) half the cores, at least 1.
int EncoderThreads(const VideoSettings& settings) {
    // Auto: half the cores, since the renderer (llvmpipe) works on the others at the same time.
    // Measured on 2 cores at 720p: 1 thread gives the same end-to-end fps as x264's own choice
    // (3 frame threads) with 30 MB less memory. x264's bytes depend on the thread count.
    return settings.threads > 0 ? settings.threads : std::max(1, core::UsableCores() / 2);
}

// Tags the stream's colours: BT.709 primaries with sRGB transfer, RGB, full range when lossless;
// else BT.709 primaries, transfer and matrix, limited range (what the scaler writes).
void TagColours(AVCodecContext* cc, bool lossless) {
    if (lossless) {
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
}

// The private options of encoder `codec_name`, for avcodec_open2; the caller frees them
// (av_dict_free). For VP9 it also sets cc->bit_rate to 0 (constant quality).
AVDictionary* EncoderOptions(const std::string& codec_name, const VideoSettings& settings,
                             AVCodecContext* cc) {
    AVDictionary* options = nullptr;
    if (codec_name == "libx264") {
        av_dict_set(&options, "preset", settings.preset.c_str(), 0);
        av_dict_set_int(&options, "crf", settings.crf, 0);
        // Closed GOPs (x264's default, stated) so --frames parts join without re-encoding.
        // With the default preset, our frames (a still background, flat shaded figures) get
        // one-step subpixel refinement and weaker adaptive quantisation: on shoot.amc at 720p
        // x264 spent 17% less CPU, for 13% more bytes and 0.14 dB more PSNR (see
        // docs/performance.md); another preset is x264's own.
        av_dict_set(&options, "x264-params",
                    settings.preset == kDefaultPreset ? kDefaultPresetParams : "open-gop=0", 0);
    } else if (codec_name == "libvpx-vp9") {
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
    return options;
}

}  // namespace

int GopFrames(const VideoSettings& settings) {
    const int gop = settings.gop_frames > 0
                        ? settings.gop_frames
                        : std::max(1, static_cast<int>(std::lround(2.0 * settings.fps)));
    return settings.lossless ? 1 : gop;
}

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

// Everything one open file needs. Owns the FFmpeg objects (freed in the destructor, in reverse
// order of creation; the muxer, destroyed last, removes an unfinished temporary file). Open()
// creates them in the order of the steps below, each step relying on the ones before it.
struct VideoSink::State {
    VideoSettings settings;  // as given, but threads resolved (EncoderThreads) once the encoder
                             // context exists
    std::string path;
    std::string codec_name;
    AVPixelFormat pixel_format = AV_PIX_FMT_YUV420P;
    std::unique_ptr<Muxer> muxer;
    AVCodecContext* codec = nullptr;
    std::unique_ptr<FrameConverter> converter;
    AVFrame* frame = nullptr;  // holds the last frame's conversion between frames
    // The last frame written, whole, when it came as a change (Frame::changed): changes are
    // applied to it, and the conversion's margins read it.
    core::Image previous;
    bool previous_valid = false;
    AVPacket* packet = nullptr;
    std::int64_t next_pts = 0;  // in 1/fps: frame k at k / fps
    // CPU seconds of the feeding thread in each stage (the encoder's own threads not counted).
    double convert_s = 0, encode_s = 0, mux_s = 0;
    AVRational codec_time_base{1, 30};
    bool finished = false;

    ~State() {
        av_packet_free(&packet);
        av_frame_free(&frame);
        avcodec_free_context(&codec);
    }

    core::Error Fail(const std::string& what, int code) const {
        return FfmpegError(core::ErrorKind::kOutput, path, what, code);
    }

    // Step 1: allocates `codec` for `encoder`, sets its size, time base (1/fps, from
    // `frame_rate` in frames per second), threads, GOP and colour tags, and opens it with the
    // codec's options. Needs `muxer` (for its global-header flag).
    core::Expected<void> OpenEncoder(const AVCodec* encoder, AVRational frame_rate) {
        codec_time_base = av_inv_q(frame_rate);
        AVCodecContext* cc = avcodec_alloc_context3(encoder);
        if (!cc) return Fail("cannot allocate the encoder", AVERROR(ENOMEM));
        codec = cc;
        cc->width = settings.width;
        cc->height = settings.height;
        cc->time_base = codec_time_base;
        cc->framerate = frame_rate;
        cc->pix_fmt = pixel_format;
        settings.threads = EncoderThreads(settings);
        cc->thread_count = settings.threads;
        cc->gop_size = GopFrames(settings);
        TagColours(cc, settings.lossless);
        if (muxer->wants_global_header()) cc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;

        AVDictionary* options = EncoderOptions(codec_name, settings, cc);
        const int rc = avcodec_open2(cc, encoder, &options);
        av_dict_free(&options);
        if (rc < 0) return Fail(fmt::format("cannot open the {} encoder", encoder->name), rc);
        return {};
    }

    // Step 2: adds the video stream to `muxer`, with the opened encoder's parameters.
    core::Expected<void> AddStream(AVRational frame_rate) {
        AVCodecParameters* params = avcodec_parameters_alloc();
        const int rc = params ? avcodec_parameters_from_context(params, codec) : AVERROR(ENOMEM);
        if (rc >= 0) {
            auto stream = muxer->AddStream(*params, codec->time_base, frame_rate);
            avcodec_parameters_free(&params);
            if (!stream) return stream.error();
        } else {
            avcodec_parameters_free(&params);
            return Fail("cannot read the encoder parameters", rc);
        }
        return {};
    }

    // Step 3: the conversion from the rendered sRGB RGBA8 to `pixel_format` (FrameConverter).
    core::Expected<void> CreateConverter() {
        const PlaneFormat format =
            settings.lossless ? PlaneFormat::kBgr0 : PlaneFormat::kYuv420Bt709;
        auto made = FrameConverter::Create(settings.width, settings.height, format);
        if (!made) return Fail(made.error().message(), 0);
        converter = std::move(*made);
        return {};
    }

    // Converts `image` into `frame`: all of it, or with `changed` only what the change reaches,
    // applied to `previous` first (`image` is valid only inside `changed` then).
    core::Expected<void> Convert(const core::ImageView& image,
                                 const std::optional<core::PixelRect>& changed) {
        Planes planes;
        for (int i = 0; i < 3; ++i) {
            planes.data[i] = frame->data[i];
            planes.stride[i] = frame->linesize[i];
        }
        const core::PixelRect whole{0, 0, settings.width, settings.height};
        if (!changed) {
            previous_valid = false;
            return converter->Convert(image, planes);
        }
        if (!previous_valid && *changed != whole) {
            return core::Error(core::ErrorKind::kInternal,
                               "a changed region came with no whole frame before it");
        }
        if (previous.width() != settings.width)
            previous = core::Image(settings.width, settings.height);
        const core::PixelRect& r = *changed;  // within `whole`, or empty (Write checks)
        if (r.empty()) return {};             // the planes hold the previous frame's conversion
        for (int y = r.y0; y < r.y1; ++y) {
            std::copy_n(
                image.row(y - r.y0), r.width() * 4,
                previous.data() + (static_cast<std::size_t>(y) * settings.width + r.x0) * 4);
        }
        previous_valid = true;
        return converter->ConvertChanged(previous.view(), r, planes);
    }

    // Step 4: the reused packet, and the reused frame with its buffer, tagged with the encoder's
    // colours. Needs `codec`.
    core::Expected<void> AllocateFrame() {
        frame = av_frame_alloc();
        packet = av_packet_alloc();
        if (!frame || !packet) return Fail("out of memory", AVERROR(ENOMEM));
        frame->format = pixel_format;
        frame->width = settings.width;
        frame->height = settings.height;
        frame->color_primaries = codec->color_primaries;
        frame->color_trc = codec->color_trc;
        frame->colorspace = codec->colorspace;
        frame->color_range = codec->color_range;
        const int rc = av_frame_get_buffer(frame, 0);
        if (rc < 0) return Fail("cannot allocate a video frame", rc);
        return {};
    }
};

VideoSink::VideoSink(std::unique_ptr<State> state) : state_(std::move(state)) {}
VideoSink::~VideoSink() = default;

// Checks come first (extension, settings, encoder present); then the muxer opens its temporary
// file and the State steps run in order. On any failure `state` is destroyed, freeing what was
// made so far.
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
    state->codec_name = CodecNameFor(settings, *container);
    state->pixel_format = PixelFormatFor(settings);
    const AVCodec* encoder = avcodec_find_encoder_by_name(state->codec_name.c_str());
    if (!encoder) {
        return state->Fail(fmt::format("this FFmpeg has no {} encoder (install libavcodec59 "
                                       "from Debian, which includes it)",
                                       state->codec_name),
                           0);
    }

    MOCAP_ASSIGN_OR_RETURN(state->muxer, Muxer::Open(path, inputs));
    const AVRational frame_rate = av_d2q(settings.fps, 1000000);  // frames per second
    MOCAP_TRY(state->OpenEncoder(encoder, frame_rate));
    MOCAP_TRY(state->AddStream(frame_rate));
    MOCAP_TRY(state->muxer->WriteHeader());
    MOCAP_TRY(state->CreateConverter());
    MOCAP_TRY(state->AllocateFrame());
    return std::unique_ptr<VideoSink>(new VideoSink(std::move(state)));
}

core::Expected<void> VideoSink::Drain(bool flushing) {
    State& s = *state_;
    for (;;) {
        int rc = 0;
        {
            core::ThreadCpuTimer timer(&s.encode_s);
            rc = avcodec_receive_packet(s.codec, s.packet);
        }
        if (rc == AVERROR(EAGAIN) || (flushing && rc == AVERROR_EOF)) return {};
        if (rc < 0) return s.Fail(fmt::format("{} encoding failed", s.codec_name), rc);
        av_packet_rescale_ts(s.packet, s.codec->time_base, s.muxer->stream()->time_base);
        core::ThreadCpuTimer timer(&s.mux_s);
        auto written = s.muxer->WritePacket(s.packet);
        av_packet_unref(s.packet);
        if (!written) return written;
    }
}

core::Expected<void> VideoSink::Write(const io::Frame& frame) {
    State& s = *state_;
    const core::ImageView& image = frame.rgba;
    const core::PixelRect whole{0, 0, s.settings.width, s.settings.height};
    const core::PixelRect area = frame.changed.value_or(whole);
    // (A change may be empty: the figure and its shadow off the frame. It brings no pixels.)
    const bool unchanged = frame.changed && area.empty();
    if (!unchanged && (Union(area, whole) != whole || image.width != area.width() ||
                       image.height != area.height() || !image.pixels)) {
        return core::Error(core::ErrorKind::kInternal,
                           fmt::format("video frame is {}x{} for a change of {}x{} at ({}, {}), "
                                       "the stream {}x{}",
                                       image.width, image.height, area.width(), area.height(),
                                       area.x0, area.y0, s.settings.width, s.settings.height));
    }
    {
        core::ThreadCpuTimer timer(&s.convert_s);
        // Keeps the last frame's conversion (copied if the encoder still holds the buffer).
        const int rc = av_frame_make_writable(s.frame);
        if (rc < 0) return s.Fail("cannot reuse the video frame", rc);
        MOCAP_TRY(s.Convert(image, frame.changed));
    }
    s.frame->pts = s.next_pts++;
    int rc = 0;
    {
        core::ThreadCpuTimer timer(&s.encode_s);
        rc = avcodec_send_frame(s.codec, s.frame);
    }
    if (rc < 0) return s.Fail(fmt::format("{} encoding failed", s.codec_name), rc);
    return Drain(false);
}

core::Expected<void> VideoSink::Finish() {
    State& s = *state_;
    if (s.finished) return {};
    int rc = 0;
    {
        core::ThreadCpuTimer timer(&s.encode_s);
        rc = avcodec_send_frame(s.codec, nullptr);
    }
    if (rc < 0) return s.Fail(fmt::format("{} encoding failed", s.codec_name), rc);
    MOCAP_TRY(Drain(true));
    {
        core::ThreadCpuTimer timer(&s.mux_s);
        MOCAP_TRY(s.muxer->Finish());
    }
    s.finished = true;
    return {};
}

std::uint64_t VideoSink::bytes_written() const { return state_->muxer->bytes_written(); }

std::vector<io::StageCpu> VideoSink::StageCpuSeconds() const {
    const State& s = *state_;
    return {{"convert", s.convert_s}, {"encode", s.encode_s}, {"mux", s.mux_s}};
}

std::string VideoSink::Describe() const {
    const State& s = *state_;
    const VideoSettings& v = s.settings;
    std::string codec;
    if (v.lossless) {
        codec = "ffv1 lossless bgr0 (sRGB), every frame a key frame";
    } else {
        const bool tuned = s.codec_name == "libx264" && v.preset == kDefaultPreset;
        codec = fmt::format("{} crf {} preset {}{} gop {} closed, yuv420p bt709 limited range",
                            s.codec_name, v.crf, v.preset, tuned ? " subme 1 aq-strength 0.6" : "",
                            s.codec->gop_size);
    }
    const Container c = s.muxer->container();
    return fmt::format("video: {} {}x{} @ {} fps, {}{}, {} encoder thread{}", ContainerName(c),
                       v.width, v.height, v.fps, codec,
                       (c == Container::kMp4 || c == Container::kMov) ? ", +faststart" : "",
                       v.threads, v.threads == 1 ? "" : "s");
}

}  // namespace mocap::video
