// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "spec/settings_reference.h"

namespace mocap::app {

Command AddSettingsCommand(CLI::App* app) {
    CLI::App* cmd = app->add_subcommand(
        "settings",
        "Print every render setting (scene-file key, flag, range, default, help) as Markdown");
    return {cmd, []() -> core::Expected<int> {
                fmt::print("{}", spec::SettingsReference());
                return 0;
            }};
}

}  // namespace mocap::app
