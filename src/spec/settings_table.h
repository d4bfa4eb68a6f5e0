// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The option table: every setting of RenderSpec declared once, with its scene-file place
// ([section] key), its command-line flag, its value type, its range or its enum's names, its
// help line and where it lands in the spec. The command-line reader (flag_reader.h), the scene
// reader (scene_reader.h), `--help` and docs/settings.md (settings_reference.h) all come from this
// table, so the two front ends cannot drift: a range is one pair of numbers, an enum's names one
// array (in settings_table.cpp), and each setting's default the spec's member initialiser.
//
// To add a setting: one entry in Table() plus the code that uses the new RenderSpec field.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/expected.h"
#include "spec/render_spec.h"

namespace mocap::spec {

// What a setting holds, as both front ends read it.
enum class ValueType {
    kBool,   // a flag; TOML true/false
    kInt,    // an integer in [lo, hi]
    kReal,   // a finite number in [lo, hi]
    kText,   // a string, parsed by the setting itself (time values, ranges, colours)
    kPath,   // a file name; in a scene file relative to the scene's folder
    kEnum,   // one of `names`
    kReals,  // `count` finite numbers in [lo, hi] (X,Y,Z on the command line, an array in TOML)
    kTexts,  // `count` strings (A,B on the command line, an array in TOML)
};

// Which spec a setting lands in.
enum class Scope {
    kRender,      // RenderSpec
    kActor,       // an ActorSpec: a scene file's [actor] tables; flags set the first actor
    kFirstActor,  // the first ActorSpec, from a render-wide section ([output] fps, [warp] ...)
    kWarpStep,    // appends one anim::WarpStep to an actor's warp (order matters)
};

// The subcommands a setting's flag belongs to (a mask).
enum Command : unsigned {
    kRenderCommand = 1u << 0,
    kJointsCommand = 1u << 1,
    kWarpCommand = 1u << 2,
    kInfoCommand = 1u << 3,
    kMotionCommands = kRenderCommand | kJointsCommand | kWarpCommand,
    kAllCommands = kMotionCommands | kInfoCommand,
};

// A value read from either front end, already of the setting's type and within its range.
// kEnum holds the index into `names`; kBool a bool; kInt an int64; kReal a double; kText and
// kPath a string; kReals and kTexts vectors.
using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                           std::vector<std::string>>;

// The specs a setting may write: `actor` is the one an actor-scoped setting lands in (for
// kFirstActor the front end passes the first).
struct Target {
    RenderSpec* render = nullptr;  // null where only an actor is read (joints, warp, info)
    ActorSpec* actor = nullptr;
};

struct Setting {
    std::string_view section;  // scene-file table ("output"); empty: command line only
    std::string_view key;      // scene-file key
    std::string_view flags;    // CLI11 names ("-o,--output", "--ball,!--no-ball"); empty: file only
    std::string_view help;     // one line, for --help and the reference
    ValueType type = ValueType::kBool;
    Scope scope = Scope::kRender;
    unsigned commands = kRenderCommand;
    double lo = 0, hi = 0;                // kInt, kReal, kReals: inclusive bounds
    int count = 0;                        // kReals, kTexts: exact count; 0 = any number
    std::vector<std::string_view> names;  // kEnum
    std::string_view value_name;          // "X,Y,Z", "A:B", ... for --help; empty: from the type
    bool accepts_number = false;          // kText: a TOML number is read as its text
    // Stores `value` into the target. Fails (kUsage) in the domain's own words, without a
    // location; the front end says where the value came from.
    std::function<core::Expected<void>(const Value& value, Target target)> apply;
    // The default, for --help and the reference ("" when there is none to show).
    std::function<std::string(const RenderSpec& defaults)> show;
    // Checks that need the whole spec (the CRF against the container), run once every source
    // is applied, only when this setting was given. May be empty.
    std::function<core::Expected<void>(const RenderSpec& spec)> check;

    // The setting's long flag ("--width"), or "" when it has none.
    std::string_view LongFlag() const;
};

// Every setting, in the order the scene reader applies a section's keys and --help lists them.
std::span<const Setting> Table();

// The scene-file sections in reference order ("actor", "output", ...), each with a title.
struct Section {
    std::string_view name;
    std::string_view title;
};
std::span<const Section> Sections();

// "an integer from 16 to 8192", "one of analytic, msaa2, ...": what the setting expects.
std::string Expectation(const Setting& setting);

// Checks a value of the setting's type against its range (kInt, kReal, kReals) or count (kReals,
// kTexts). The error's message reads after the setting's name: "is 9000 (expected an integer
// from 16 to 8192)".
core::Expected<void> CheckValue(const Setting& setting, const Value& value);

// The value of an enum setting named `text` (its index), or an error as for CheckValue.
core::Expected<Value> EnumValue(const Setting& setting, std::string_view text);

// Where a given setting's value came from, for errors found after all sources are applied.
struct Origin {
    const Setting* setting = nullptr;
    std::string flag;   // the flag as typed, when from the command line
    core::FileLoc loc;  // the value's place, when from a scene file
    std::string table;  // the scene table it was read from ("actor 2"); empty: its section
    int actor = 0;      // the actor an actor setting or warp step landed in
};

// What a failure found only once the clips are loaded is about (a loop range past the clip's
// end, an unknown ball bone, a frame past the output's end), so it can be located at the value.
struct Blame {
    std::string_view key;  // the setting's scene key ("frames", "release"); empty: a warp step
    int actor = 0;
    int step = -1;  // with an empty key: the index in that actor's warp steps
};

// `error` located at the origin of what `blame` names, or unchanged when no source gave that
// value (a default, or a setting the command line does not name).
core::Error LocateBlame(const core::Error& error, const Blame& blame,
                        std::span<const Origin> given);

// Runs the `check` of every setting in `given`, and the spec-wide rules; the first failure is
// located at its origin (a flag: kUsage; a scene value: kInput at FILE:LINE:COL).
core::Expected<void> CheckGiven(const RenderSpec& spec, std::span<const Origin> given);

// `error`'s message, located at `origin` (see CheckGiven).
core::Error Locate(const Origin& origin, const core::Error& error);

// The name of a GL backend as --gl spells it, for messages (the table owns the names).
std::string_view Name(gl::Backend value);
// The antialiasing mode named `name` (as --aa spells it), for tools outside the front ends.
std::optional<render::Antialiasing> AntialiasingNamed(std::string_view name);

}  // namespace mocap::spec
