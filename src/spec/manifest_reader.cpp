// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/manifest_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "core/file_io.h"
#include "spec/toml_spec_reader.h"

namespace mocap::spec {
namespace {

std::string TomlText(const toml::table* table) {
    if (!table) return "";
    std::ostringstream text;
    text << toml::toml_formatter(*table);
    return text.str();
}

// A clip with no output is written as its motion's name with .mp4, beside the other outputs.
void DefaultOutput(const std::string& path, const std::optional<std::string>& output_base,
                   RenderSpec* spec) {
    if (!spec->output.path.empty()) return;
    namespace fs = std::filesystem;
    const fs::path base = output_base ? fs::path(*output_base) : fs::path(path).parent_path();
    const fs::path stem = fs::path(spec->actors.front().MotionFile()).stem();
    spec->output.path = (base / stem).string() + ".mp4";
}

ManifestClip ReadClip(const toml::table* defaults, const toml::table& clip, const std::string& path,
                      const std::optional<std::string>& output_base) {
    ManifestClip out;
    out.loc = core::FileLoc{path, static_cast<int>(clip.source().begin.line),
                            static_cast<int>(clip.source().begin.column)};
    out.settings_text = TomlText(defaults) + "\n[[clip]]\n" + TomlText(&clip);
    // A clip whose settings fail is still named by its output where the table gives one.
    out.output_hint = clip["output"].value_or(clip["output"]["path"].value_or(std::string()));
    TomlSpecReader reader(path, &out.spec, &out.given, output_base);
    if (auto read = reader.ReadClip(defaults, clip); !read) {
        out.error = read.error();
        return out;
    }
    DefaultOutput(path, output_base, &out.spec);
    return out;
}

}  // namespace

core::Expected<Manifest> ReadManifestFile(const std::string& path,
                                          const std::optional<std::string>& output_base) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path, kMaxManifestBytes));
    return ReadManifestText(text, path, output_base);
}

core::Expected<Manifest> ReadManifestText(std::string_view text, const std::string& path,
                                          const std::optional<std::string>& output_base) {
    MOCAP_ASSIGN_OR_RETURN(const toml::table root, ParseToml(text, path));
    const TomlSpecReader locator(path, nullptr, nullptr);
    Manifest manifest;
    for (const auto& [k, v] : root) {
        const std::string_view key = k.str();
        const bool ok = (key == "title" && v.is_string()) || (key == "defaults" && v.is_table()) ||
                        (key == "clip" && v.is_array_of_tables());
        const bool known = key == "title" || key == "defaults" || key == "clip";
        if (!ok && known) {
            return locator.At(v.source(), fmt::format("{} has the wrong type (expected {})", key,
                                                      key == "title"      ? "a string"
                                                      : key == "defaults" ? "a table, [defaults]"
                                                                          : "[[clip]] tables"));
        }
        if (!ok) {
            return locator.At(k.source(), fmt::format("'{}' is not a manifest's (expected title = "
                                                      "\"...\", [defaults] and [[clip]] tables)",
                                                      key));
        }
    }
    manifest.title = root["title"].value_or(std::string());
    const toml::table* defaults = root["defaults"].as_table();
    const toml::array* clips = root["clip"].as_array();
    if (!clips || clips->empty()) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           "the manifest has no [[clip]] tables (expected one per clip, with "
                           "skeleton, motion and output)");
    }
    for (const toml::node& clip : *clips) {
        manifest.clips.push_back(ReadClip(defaults, *clip.as_table(), path, output_base));
    }
    return manifest;
}

}  // namespace mocap::spec
