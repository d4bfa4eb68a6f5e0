// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The image file backend: OpenImageIO lives in a module (libmocap_oiio.so) that is loaded the
// first time an image is read or written, not at program start. OIIO's dependency tree (OpenVDB,
// GDAL, OpenColorIO, ... about 120 MB resident and half a second of loading) then costs nothing
// for the commands that never touch an image file, such as `render -o clip.mp4` or `info`.
//
// The module is looked for, in order: $MOCAP_IMAGE_MODULE; beside the executable; in
// ../lib/mocap-render/ from the executable (an installed tree); where the build put it.
#pragma once

#include <string>

#include "core/expected.h"
#include "core/image.h"
#include "io/image_compare.h"

namespace mocap::io {

// What the module provides (see image_file.h and image_compare.h for each contract). Built by
// the same compiler in the same build, so C++ types cross the boundary safely.
struct ImageBackend {
    bool (*can_write)(const std::string& path);
    core::Expected<void> (*write_rgba8)(const std::string& path, const core::ImageView& image);
    core::Expected<void> (*write_linear)(const std::string& path,
                                         const core::FloatImageView& image);
    core::Expected<core::Image> (*read_rgba8)(const std::string& path, int max_side);
    core::Expected<core::FloatImage> (*read_linear)(const std::string& path, int max_side);
    core::Expected<CompareResult> (*compare)(const std::string& a, const std::string& b,
                                             const CompareThresholds& thresholds);
    core::Expected<CompareResult> (*compare_pixels)(const core::ImageView& a,
                                                    const core::ImageView& b,
                                                    const CompareThresholds& thresholds);
    core::Expected<void> (*write_diff)(const std::string& a, const std::string& b,
                                       const std::string& out, float gain);
    // Draws `text` into `image` with its baseline's left end (or with `centred`, its middle) at
    // (x, y) pixels, white with a dark shadow, `size` pixels high. Only ASCII is drawn as itself:
    // each other character (a UTF-8 sequence) is drawn as '?', because OpenImageIO 2.4's text
    // rendering draws them as the wrong glyphs.
    core::Expected<void> (*draw_label)(core::Image* image, int x, int y, const std::string& text,
                                       int size, bool centred);
};

// Loads the module once (thread-safe) and returns its table; a kInternal error naming the places
// searched when it cannot be loaded.
core::Expected<const ImageBackend*> GetImageBackend();

}  // namespace mocap::io
