// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// PictureReader: the pictures of a video file, or of one image file (a one-picture "video"),
// decoded in process with libavformat/libavcodec, one at a time in presentation order. This is
// the path `compare` reads both images and videos through, so that a frame scores the same
// whether it came from a PNG or from a lossless video.
#pragma once

#include <memory>
#include <string>

#include "core/expected.h"
#include "core/image.h"

struct AVFrame;
struct AVInputFormat;

namespace mocap::video {

// True for FFmpeg's still-image readers (image2, png_pipe, jpeg_pipe, ...), which present one
// picture as a one-frame "video".
bool IsImageDemuxer(const AVInputFormat& format);

// Largest picture read: 16384 pixels per side and 64 M pixels in all, checked from the header.
inline constexpr int kMaxPictureSide = 16384;
inline constexpr long long kMaxPicturePixels = 64LL << 20;

class PictureReader {
  public:
    // Opens `path` (a regular file, checked first: never a FIFO or a device) and its best video
    // stream. kInput errors name the file.
    static core::Expected<std::unique_ptr<PictureReader>> Open(const std::string& path);
    ~PictureReader();

    // The next picture (valid until the next call), or nullptr after the last.
    core::Expected<const AVFrame*> Next();

    // The presentation time of `frame` (one Next returned), in seconds from the stream's start.
    double TimeOf(const AVFrame& frame) const;

    bool is_video() const;      // false for an image file
    double frame_rate() const;  // the stream's average rate (0 for an image)
    int width() const;
    int height() const;
    const std::string& path() const;

    struct State;  // opaque: the FFmpeg contexts

  private:
    explicit PictureReader(std::unique_ptr<State> state);
    std::unique_ptr<State> state_;
};

// The picture as RGBA8, converted with the matrix and range it is tagged with (BT.601 when
// untagged, as players assume); RGB pictures are copied. Alpha is opaque unless it has alpha.
core::Expected<core::Image> ToRgba(const AVFrame& frame);

struct AvFrameDeleter {
    void operator()(AVFrame* frame) const;
};
using OwnedFrame = std::unique_ptr<AVFrame, AvFrameDeleter>;

// A copy of `image` as an RGBA frame, for a picture FFmpeg cannot decode but OpenImageIO can.
core::Expected<OwnedFrame> FrameOfRgba(const core::ImageView& image);

}  // namespace mocap::video
