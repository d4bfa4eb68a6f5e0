// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The command-line front end of the option table: registers, on one CLI11 subcommand, the flag
// of every setting the subcommand takes (in option groups by section), and after parsing applies
// the flags that were given to a spec. Flags are applied after a scene file, so they override
// it; warp steps are applied in command-line order. Errors name the flag (kUsage).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "spec/settings_table.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace mocap::spec {

class FlagReader {
  public:
    // Registers the flags of the settings whose `commands` include `command`, but for the
    // settings whose scene keys or long flags are in `except` (a command that gives those flags its
    // own meaning). `cmd` must outlive the reader.
    FlagReader(CLI::App* cmd, Command command, std::span<const std::string_view> except = {});

    // Applies the given flags: render-wide settings to `target.render` (which may be null when
    // the command takes none), actor settings to `target.actor`. Appends each flag's origin to
    // `given`.
    core::Expected<void> Apply(Target target, std::vector<Origin>* given) const;

    // The given flags of settings (those with a scene key: not -q, -v or --json, which change
    // how a command reports, not what it makes) as text, in the order Apply applies them
    // ("--width=640 --speed=0.5"): equal for command lines that ask for equal outputs.
    std::string GivenText() const;

    // The given flags applied to a default actor: for commands that read one actor and no
    // render-wide setting (info, warp).
    core::Expected<ActorSpec> ReadActor() const;

  private:
    struct Bound {
        const Setting* setting;
        CLI::Option* option;
    };
    core::Expected<Value> ValueOf(const Bound& bound, std::size_t occurrence) const;
    // Calls `visit` with each given flag and the occurrence of it to use, in the order Apply
    // applies them: each setting's last occurrence in table order, then the warp steps in
    // command-line order. Stops at the first failure.
    core::Expected<void> ForEachGiven(
        const std::function<core::Expected<void>(const Bound&, std::size_t)>& visit) const;
    std::vector<Bound> bound_;
    CLI::App* steps_ = nullptr;  // the option group holding the warp steps (owned by the command)
};

}  // namespace mocap::spec
