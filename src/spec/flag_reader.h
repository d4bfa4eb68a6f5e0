// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The command-line front end of the option table: registers, on one CLI11 subcommand, the flag
// of every setting the subcommand takes (in option groups by section), and after parsing applies
// the flags that were given to a spec. Flags are applied after a scene file, so they override
// it; warp steps are applied in command-line order. Errors name the flag (kUsage).
#pragma once

#include <vector>

#include "spec/settings_table.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace mocap::spec {

class FlagReader {
  public:
    // Registers the flags of the settings whose `commands` include `command`. `cmd` must
    // outlive the reader.
    FlagReader(CLI::App* cmd, Command command);

    // Applies the given flags: render-wide settings to `target.render` (which may be null when
    // the command takes none), actor settings to `target.actor`. Appends each flag's origin to
    // `given`.
    core::Expected<void> Apply(Target target, std::vector<Origin>* given) const;

    // The given flags applied to a default actor: for commands that read one actor and no
    // render-wide setting (info, warp).
    core::Expected<ActorSpec> ReadActor() const;

  private:
    struct Bound {
        const Setting* setting;
        CLI::Option* option;
    };
    core::Expected<Value> ValueOf(const Bound& bound, std::size_t occurrence) const;
    std::vector<Bound> bound_;
    CLI::App* steps_ = nullptr;  // the option group holding the warp steps (owned by the command)
};

}  // namespace mocap::spec
