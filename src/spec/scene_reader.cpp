// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/scene_reader.h"

#include <cctype>

#include "core/file_io.h"
#include "spec/toml_spec_reader.h"

namespace mocap::spec {

bool IsTomlPath(std::string_view path) {
    return path.size() > 5 && core::HasExtension(path, ".toml");
}

core::Expected<void> ReadSceneFile(const std::string& path, RenderSpec* spec,
                                   std::vector<Origin>* given) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path, kMaxSceneFileBytes));
    spec->scene_files.push_back(path);
    return ReadSceneText(text, path, spec, given);
}

core::Expected<void> ReadSceneText(std::string_view text, const std::string& path, RenderSpec* spec,
                                   std::vector<Origin>* given) {
    MOCAP_ASSIGN_OR_RETURN(const toml::table root, ParseToml(text, path));
    return TomlSpecReader(path, spec, given).ReadScene(root);
}

}  // namespace mocap::spec
