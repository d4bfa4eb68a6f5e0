// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// One side of a comparison, as the user names it: an image file, an image sequence (a frame
// pattern such as out/%04d.png or out/####.png, or a folder of images), or a video file.
#pragma once

#include <string>
#include <vector>

#include "core/expected.h"

namespace mocap::compare {

enum class InputKind { kImage, kSequence, kVideo };

// "image", "sequence", "video".
const char* InputKindName(InputKind kind);

struct FrameFile {
    int number = 0;    // the frame number in the file's name (0 for a lone image)
    std::string path;  // the file
};

struct CompareInput {
    std::string text;  // as given
    InputKind kind = InputKind::kImage;
    std::vector<FrameFile> files;  // an image: itself; a sequence: by frame number; a video: none
};

// A pattern's files are those its prefix, digits and suffix match; a folder's are its image files
// (by extension: png, jpg, jpeg, exr, tif, tiff, bmp, tga, hdr, webp, ppm, dpx), each numbered by
// the last run of digits in its name. kInput errors: no file matches, a folder that cannot be
// read, two files with one number.
core::Expected<CompareInput> ResolveCompareInput(const std::string& text);

}  // namespace mocap::compare
