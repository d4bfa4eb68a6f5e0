// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// A batch's gallery: OUTDIR/index.html, one static page (no framework, no network: it works from
// file://) with a poster per clip, its facts (frames, duration, source, warp) and links to its
// video and contact sheet, grouped by folder, with a filter box (its words must all be in a
// clip's name, source or warp; kept in the address as index.html#q=WORDS so a filtered view can
// be linked to). A failed clip shows its error.
// Once loaded, the page counts its images on <body> (data-images, data-broken), so a browser
// test can ask it whether any is broken.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "batch/clip_record.h"
#include "core/expected.h"

namespace mocap::batch {

struct GalleryEntry {
    std::string name;  // the clip: its output, relative to the batch's folder
    bool failed = false;
    std::string error;  // when failed
    std::optional<ClipFacts> facts;
    std::string video, poster, sheet;  // its files (paths as the spec names them), or empty
};

// Writes `out_dir`/index.html (atomically), links relative to `out_dir`.
core::Expected<void> WriteGallery(const std::string& out_dir, std::string_view title,
                                  std::span<const GalleryEntry> entries);

}  // namespace mocap::batch
