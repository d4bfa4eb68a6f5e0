// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Batch manifests: a TOML file of render specs, one per clip.
//
//   title = "CMU previews"          # optional: the gallery's title
//   [defaults]                      # any scene setting, for every clip:
//   ball = false                    #   an actor's keys at its top, as in a clip,
//   [defaults.output]               #   and the sections of a scene file below it
//   width = 640
//
//   [[clip]]
//   skeleton = "subjects/01/01.asf" # an actor's keys: skeleton, motion, scale, ball, ...
//   motion = "subjects/01/01_01.amc"
//   output = "01/01_01.mp4"         # default: the motion's name with .mp4
//   [clip.warp]                     # any section of a scene file, over the defaults'
//   steps = [{ speed = 0.5 }]
//
// A clip is read as a scene (scene_reader.h) over the defaults: the defaults' values first, the
// clip's over them; warp steps given by the clip replace the defaults' of the same place.
// Paths are relative to the manifest's folder, outputs to `output_base` when it is given.
// A clip whose settings are wrong keeps its error (the batch reports it and goes on); a file
// that is not a manifest is one kInput error at FILE:LINE:COL.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spec/settings_table.h"

namespace mocap::spec {

// Largest manifest read (a clip's row is about 100 bytes: this is about half a million clips).
inline constexpr std::uint64_t kMaxManifestBytes = std::uint64_t{64} << 20;

struct ManifestClip {
    core::FileLoc loc;                 // the clip's [[clip]] table
    std::optional<core::Error> error;  // its settings are wrong: it fails, the others go on
    RenderSpec spec;                   // the defaults, then the clip's settings
    std::vector<Origin> given;
    std::string settings_text;  // the defaults' and the clip's tables as TOML (a fingerprint)
    std::string output_hint;    // the output as the clip's table writes it ("" if it does not)
};

struct Manifest {
    std::string title;
    std::vector<ManifestClip> clips;  // in file order
};

core::Expected<Manifest> ReadManifestFile(const std::string& path,
                                          const std::optional<std::string>& output_base);

// ReadManifestFile on the file's text, named `path` (and relative paths based on it).
core::Expected<Manifest> ReadManifestText(std::string_view text, const std::string& path,
                                          const std::optional<std::string>& output_base);

}  // namespace mocap::spec
