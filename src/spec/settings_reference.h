// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The settings reference, generated from the option table: every scene-file key and flag with
// its type or range, its default and its help, by section. `mocap-render settings` prints it;
// docs/settings.md is its output (a test keeps the two equal).
#pragma once

#include <string>

namespace mocap::spec {

// The reference as Markdown.
std::string SettingsReference();

}  // namespace mocap::spec
