// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The clips of a batch, as render specs: from a manifest (spec/manifest_reader.h), or found in a
// folder tree of clips laid out as the CMU database is (subjects/NN/NN.asf beside NN_MM.amc),
// one video per clip in a mirrored tree. The list's order is deterministic (the manifest's, or
// the paths' byte order), so that shards of it are the same on every machine.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "spec/frame_range.h"
#include "spec/render_spec.h"
#include "spec/settings_table.h"

namespace mocap::batch {

struct BatchClip {
    std::string name;                  // for messages: the output, relative to the batch's folder
    std::optional<core::Error> error;  // it cannot be rendered as asked: it fails, others go on
    spec::RenderSpec spec;
    std::vector<spec::Origin> given;
    std::string asked;  // what was asked, as text (the manifest's tables): part of its fingerprint
};

struct ClipList {
    std::string title;  // the gallery's: the manifest's `title`, or the folder's name
    std::vector<BatchClip> clips;
};

// The manifest's clips; outputs relative to `output_dir` when it is given, else to the manifest.
core::Expected<ClipList> ClipsFromManifest(const std::string& path,
                                           const std::optional<std::string>& output_dir);

// Every .amc and .bvh file under `dir` (links to folders not followed), each a clip with the
// default spec, in byte order of their paths; a folder that cannot be read is a failed clip. An AMC
// is paired with the ASF of its folder: the only one, or else the one whose name is the longest
// prefix of the AMC's (01.asf for 01_02.amc); a folder with no ASF, or several and none a prefix,
// fails that clip with an error naming the folder. Outputs mirror the tree under `output_dir`:
// DIR/a/b/01_02.amc -> OUTDIR/a/b/01_02`extension` (".mp4"). Fails (kInput) when `dir` is not a
// readable folder.
core::Expected<ClipList> ClipsFromDirectory(const std::string& dir, const std::string& output_dir,
                                            const std::string& extension);

// Shard K of N: the clips at positions K-1, K-1+N, K-1+2N, ... (disjoint, and every clip in one
// shard; interleaved, so that clips of one folder spread across shards).
std::vector<BatchClip> ShardOf(std::vector<BatchClip> clips, const spec::Chunk& shard);

// The still (the middle frame) and the contact sheet beside a video: NAME.poster.png and
// NAME.sheet.png for NAME.mp4 ('%' and '#' in NAME become '_', as images read them as frame
// patterns).
std::string PosterPath(const std::string& video);
std::string SheetPath(const std::string& video);

// Every file a clip writes: its output, beside a video its poster and sheet, and its record.
std::vector<std::string> ClipFiles(const spec::RenderSpec& spec);

// A clip that would write a file another clip before it writes too fails, naming that clip.
void RefuseSharedOutputs(std::vector<BatchClip>* clips);

}  // namespace mocap::batch
