// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The scene-file front end of the option table: `render SCENE.toml` reads a TOML file (toml++)
// whose [section] key = value pairs are the table's settings (docs/settings.md lists them all).
// [actor] (one) or [[actor]] (several, up to kMaxActors) hold the actors; each needs skeleton
// and motion. Paths are relative to the scene file. Sections are applied in the order of
// Sections(), a section's keys in table order; warp steps in file order (an actor's own `warp`
// steps, then [warp] steps). Unknown sections or keys, wrong types and values out of range are
// kInput errors at the FILE:LINE:COL of the offending key or value.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "spec/settings_table.h"

namespace mocap::spec {

// Largest scene file read (a scene is a few hundred bytes; this bounds the parser's memory).
inline constexpr std::uint64_t kMaxSceneFileBytes = std::uint64_t{1} << 20;

// Reads the scene at `path` into `spec` (its actors replaced by the scene's), appending the
// origin of every value read to `given`, and `path` to spec->scene_files.
core::Expected<void> ReadSceneFile(const std::string& path, RenderSpec* spec,
                                   std::vector<Origin>* given);

// ReadSceneFile on the file's text: `path` names the file in errors and is the base of relative
// paths. For tests and the fuzzer.
core::Expected<void> ReadSceneText(std::string_view text, const std::string& path, RenderSpec* spec,
                                   std::vector<Origin>* given);

// True for a path ending in .toml (any case): a scene file, or a batch manifest.
bool IsTomlPath(std::string_view path);

}  // namespace mocap::spec
