// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/settings_reference.h"

#include <fmt/format.h>

#include "spec/settings_table.h"

namespace mocap::spec {
namespace {

// `text` with the characters Markdown tables treat specially escaped.
std::string Cell(std::string_view text) {
    std::string out;
    for (char c : text) {
        if (c == '|') out += '\\';
        out += c;
    }
    return out;
}

std::string FlagsCell(const Setting& s) {
    if (s.flags.empty()) return "";
    std::string flags(s.flags);
    std::string out;
    std::size_t pos = 0;
    while (pos <= flags.size()) {
        std::size_t comma = flags.find(',', pos);
        if (comma == std::string::npos) comma = flags.size();
        std::string name = flags.substr(pos, comma - pos);
        if (!name.empty() && name[0] == '!') name = name.substr(1);
        if (!out.empty()) out += " ";
        out += "`" + name + "`";
        pos = comma + 1;
    }
    return out;
}

}  // namespace

std::string SettingsReference() {
    const RenderSpec defaults;
    std::string out =
        "# Settings reference\n\n"
        "Generated from the option table (`src/spec/settings_table.cpp`) by `mocap-render "
        "settings`; do not edit by hand.\n"
        "Every key of a scene file (`render SCENE.toml`) and its command-line flag. A flag "
        "given with a scene file overrides the file's key; flags set the first actor. "
        "Paths in a scene file are relative to the file. A setting with no key is a flag only; "
        "one with no flag is a scene-file key only.\n";
    for (const Section& section : Sections()) {
        out += fmt::format("\n## {}\n\n", section.title);
        out += "| key | flag | value | default | what it does |\n|---|---|---|---|---|\n";
        for (const Setting& s : Table()) {
            if (s.section != section.name) continue;
            const bool cli_only = s.key.empty();
            const std::string shown = s.show ? s.show(defaults) : "";
            out += fmt::format("| {} | {} | {} | {} | {} |\n",
                               cli_only ? "" : fmt::format("`{}`", s.key), FlagsCell(s),
                               Cell(Expectation(s)), shown.empty() ? "" : Cell("`" + shown + "`"),
                               Cell(s.help));
        }
    }
    return out;
}

}  // namespace mocap::spec
