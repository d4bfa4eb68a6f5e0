// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Test helper: writes RGBA8 pictures as a lossless video (PNG pictures in Matroska, through
// libavformat/libavcodec, independently of the renderer's writer) with presentation times of the
// test's choosing, so that a test can make a video with a dropped frame (a gap in the times) or
// a picture shown late.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace mocap::testing {

// Writes `frames` to `path` (.mkv), frame i at pts_ms[i] milliseconds, the stream's rate `fps`.
// Returns "" or what failed.
std::string WriteLosslessVideo(const std::string& path, const std::vector<core::Image>& frames,
                               const std::vector<std::int64_t>& pts_ms, int fps);

}  // namespace mocap::testing
