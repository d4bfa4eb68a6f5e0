// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Inside the spec module: TOML tables of the option table's settings into a RenderSpec, shared
// by the scene reader (scene_reader.h: one scene per file) and the batch manifest reader
// (manifest_reader.h: a clip's tables over the manifest's defaults). Errors are kInput at the
// FILE:LINE:COL of the offending key or value.
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "spec/settings_table.h"

namespace mocap::spec {

// Parses `text` (named `path` in errors). Refuses keys and values nested deeper than a scene
// needs, before toml++ (which recurses per level) sees them.
core::Expected<toml::table> ParseToml(std::string_view text, const std::string& path);

class TomlSpecReader {
  public:
    // Reads into `spec`, appending the origin of every value read to `given`. Paths are
    // relative to `path`'s folder; the output path to `output_base` when it is set.
    TomlSpecReader(const std::string& path, RenderSpec* spec, std::vector<Origin>* given,
                   std::optional<std::string> output_base = std::nullopt);

    // A scene file: [actor] or [[actor]] (the spec's actors replaced by them) and the sections.
    core::Expected<void> ReadScene(const toml::table& root);

    // A manifest clip: `defaults` (may be null), then `clip` over it. Each is a scene whose
    // actor keys may also stand at its top (skeleton = "..."), applying to every actor, and
    // whose `output` may be the output path as a string. A clip's warp steps replace the
    // defaults' steps of the same place rather than adding to them.
    core::Expected<void> ReadClip(const toml::table* defaults, const toml::table& clip);

    // An error at `where` in this file.
    core::Error At(const toml::source_region& where, std::string what) const;

  private:
    core::Expected<void> CheckSections(const toml::table& root) const;
    core::Expected<void> CheckClipKeys(const toml::table& layer) const;
    core::Expected<void> ReadActors(const toml::table& root);
    core::Expected<void> ReadClipActors(const toml::table* defaults, const toml::table& clip);
    core::Expected<void> ReadClipSections(const toml::table* defaults, const toml::table& clip);
    core::Expected<void> ReadClipOutputPath(const toml::table& layer);
    core::Expected<void> CheckActors(std::string_view where) const;
    // The keys of one table; `extra` keys are known and skipped (a clip's sections); warp steps
    // are read unless `steps` is false.
    core::Expected<void> ReadTable(const toml::table& table, std::string_view section,
                                   Target target, std::string name = "",
                                   const std::vector<std::string>& extra = {}, bool steps = true);
    core::Expected<void> ReadSteps(const toml::node& node, const std::string& name,
                                   std::string_view key, Target target);
    core::Expected<void> ApplyNode(const Setting& s, const toml::node& node,
                                   const std::string& name, Target target);
    core::Expected<Value> ValueOf(const Setting& s, const toml::node& node) const;
    std::string Relative(const std::string& p, bool output = false) const;

    const std::string& path_;
    const std::string base_;
    const std::optional<std::string> output_base_;
    RenderSpec* spec_;
    std::vector<Origin>* given_;
};

}  // namespace mocap::spec
