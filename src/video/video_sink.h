// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// VideoSink: encodes rendered frames (sRGB RGBA8) into a video file in process, with libavcodec
// and swscale, through a Muxer (temporary file, renamed when complete).
//  - H.264 (libx264) in .mp4/.mkv/.mov, VP9 (libvpx-vp9) in .webm: yuv420p, BT.709 primaries,
//    transfer and matrix, limited range, all tagged in the stream; width and height must be even.
//  - Lossless: FFV1 in .mkv, RGB (bgr0), every frame intra: decoding gives
//    back the rendered bytes exactly. Any size.
// Frame k has the presentation time k / fps exactly (time base 1/fps where the container keeps
// it). GOPs are closed and start with a key frame, so files rendered from consecutive --frames
// ranges with the same settings can be joined without re-encoding (see concat.h). The encoder is
// deterministic: the same frames and settings give the same file, whatever the thread timing.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/expected.h"
#include "io/frame_sink.h"

namespace mocap::video {

// Bounds VideoSettings must stay within (VideoSettings::Validate); settings tables reuse them.
inline constexpr int kMaxCrf = 63;  // VP9's largest crf (x264's is 51: CheckCrf)
inline constexpr int kMaxGopFrames = 100000;
inline constexpr int kMaxEncoderThreads = 64;

// The encoder settings of one video file. A plain value; VideoSink::Open validates it against
// the output path (whose extension picks the container and codec).
// The default x264 preset, and the x264 parameters mocap-render sets with it (besides closed
// GOPs, which every preset gets): subme=1 and aq-strength=0.6, measured faster at a higher PSNR
// on rendered frames (docs/performance.md).
inline constexpr std::string_view kDefaultPreset = "veryfast";
inline constexpr const char* kDefaultPresetParams = "open-gop=0:subme=1:aq-strength=0.6";

struct VideoSettings {
    int width = 1280;  // pixels
    int height = 720;
    double fps = 30.0;                   // output frames per second
    int crf = 20;                        // constant rate factor: 0..51 for x264, 0..63 for VP9
    std::string preset{kDefaultPreset};  // x264 preset (ultrafast ... veryslow); mapped for VP9
    int gop_frames = 0;                  // frames per GOP (key frame interval); 0 = 2 s of video
    bool lossless = false;               // FFV1 (needs .mkv)
    int threads = 0;  // encoder threads; 0 = half the cores (at least 1), at most
                      // kMaxEncoderThreads. The encoded bytes depend on it: pin it for files
                      // identical across machines.

    // Checks the settings for a file at `path` (its extension picks the codec; an unknown one is
    // left to VideoSink::Open). Fails (kUsage, no location; the message names the quantity,
    // e.g. "crf 60 is outside 0..51 for H.264") on:
    //  - a frame rate outside (0, 1000] fps;
    //  - lossless outside .mkv (CheckLossless);
    //  - a width or height < 1, or, unless lossless, an odd one (yuv420p);
    //  - unless lossless, a crf outside the codec's range (CheckCrf) or an unknown preset
    //    (CheckPreset);
    //  - gop_frames outside 0..kMaxGopFrames, threads outside 0..kMaxEncoderThreads.
    core::Expected<void> Validate(std::string_view path) const;
};

// Frames per GOP (from one key frame to the next): 1 (all intra) when lossless, else
// settings.gop_frames, or 2 s of video (at least 1 frame) when that is 0.
int GopFrames(const VideoSettings& settings);

// True when `path` names a .webm file, which is encoded with VP9 (any other video: H.264).
bool IsVp9Path(std::string_view path);

// The settings' single checks, for callers that read one value at a time (kUsage, no location):
// a crf in 0..51 for H.264 or 0..kMaxCrf for VP9; a preset that is one of x264's names
// (ultrafast ... veryslow); lossless only in a .mkv file.
core::Expected<void> CheckCrf(int crf, bool vp9);
core::Expected<void> CheckPreset(std::string_view preset);
core::Expected<void> CheckLossless(bool lossless, std::string_view path);

class VideoSink final : public io::FrameSink {
  public:
    // Checks the extension (kUsage when it is not a video) and the settings
    // (VideoSettings::Validate; its message is prefixed "output 'PATH': "), opens the encoder
    // (kOutput with FFmpeg's message when it fails) and the temporary output file.
    static core::Expected<std::unique_ptr<VideoSink>> Open(
        const std::string& path, const VideoSettings& settings,
        std::span<const std::string> inputs = {});
    ~VideoSink() override;

    // Converts and encodes one frame (its size must be the settings' size). Frames are numbered
    // in the order written; `frame.number` is not used for timing.
    core::Expected<void> Write(const io::Frame& frame) override;
    // Frames may bring only what changed (io::Frame::changed); the sink keeps the last one.
    bool accepts_changes() const override { return true; }
    // Flushes the encoder, writes the trailer and renames the file into place.
    core::Expected<void> Finish() override;
    std::uint64_t bytes_written() const override;
    std::string Describe() const override;
    // "convert" (RGBA to the encoder's planes), "encode" (libavcodec, on the feeding thread;
    // with more than one encoder thread the others' time is not in it), "mux" (writing).
    std::vector<io::StageCpu> StageCpuSeconds() const override;

  private:
    struct State;
    explicit VideoSink(std::unique_ptr<State> state);
    core::Expected<void> Drain(bool flushing);
    std::unique_ptr<State> state_;
};

}  // namespace mocap::video
