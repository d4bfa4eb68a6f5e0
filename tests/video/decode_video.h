// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Test helper: decodes a whole video file with libavformat/libavcodec (independently of the
// writer) and reports what a player would see: the stream's codec, size, pixel format, colour
// tags, every frame's presentation time, and every frame converted back to RGBA8 (full range,
// with the matrix the stream is tagged with).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/image.h"

namespace mocap::testing {

struct DecodedVideo {
    std::string error;         // non-empty when the file could not be decoded
    std::string container;     // libavformat's demuxer name, e.g. "mov,mp4,m4a,3gp,3g2,mj2"
    std::string codec;         // e.g. "h264", "vp9", "ffv1"
    std::string pixel_format;  // e.g. "yuv420p"
    std::string primaries, transfer, matrix, range;  // e.g. "bt709", "bt709", "bt709", "tv"
    int width = 0, height = 0;
    double frame_rate = 0;            // frames per second (the stream's average rate)
    double duration_s = 0;            // the stream's duration (else the container's)
    std::vector<double> pts_s;        // each decoded frame's presentation time, in order
    std::vector<bool> key_frame;      // each decoded frame's key-frame flag
    std::vector<core::Image> frames;  // decoded RGBA8 (when keep_frames)
};

DecodedVideo DecodeVideo(const std::string& path, bool keep_frames = true);

// Passes when the stream is yuv420p tagged BT.709 (primaries, transfer, matrix), limited range.
::testing::AssertionResult IsBt709Yuv420pLimited(const DecodedVideo& v);

// True when the two images have the same size and the same RGB bytes (alpha ignored).
bool SameRgb(const core::Image& a, const core::Image& b);

// Peak signal-to-noise ratio (dB) over the RGB channels of two equally sized images.
double Psnr(const core::Image& a, const core::Image& b);

}  // namespace mocap::testing
