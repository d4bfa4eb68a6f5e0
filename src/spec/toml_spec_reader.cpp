// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/toml_spec_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "bvh/bvh_parser.h"
#include "core/file_io.h"

namespace mocap::spec {
namespace {

// An integer value: an integer node, or a float node holding an integer in int64 range (toml++'s
// own value<int64_t>() converts out-of-range floats with undefined behaviour).
std::optional<std::int64_t> IntegerOf(const toml::node& node) {
    if (const auto* i = node.as_integer()) return i->get();
    if (const auto* f = node.as_floating_point()) {
        const double v = f->get();
        if (std::isfinite(v) && v >= -9.2e18 && v <= 9.2e18 && v == std::floor(v)) {
            return static_cast<std::int64_t>(v);
        }
    }
    return std::nullopt;
}

// A number node as a double. (toml++'s value<double>() of an integer beyond 2^53 in size is
// empty: dereferenced, it read as an arbitrary number; -9223372036854775808 passed a range check.)
std::optional<double> RealOf(const toml::node& node) {
    if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = node.as_floating_point()) return f->get();
    return std::nullopt;
}

// toml++ recurses once per level of nested tables, so a key of tens of thousands of dotted parts
// ([a.a.a...]) overflows the stack. Before parsing, this counts the nesting a key or value can
// reach (dotted parts plus open brackets and braces, outside strings and comments) and refuses
// more than kMaxNesting; a scene needs 3 ([warp] steps = [{ ... }]).
constexpr int kMaxNesting = 512;

std::optional<core::Error> CheckNesting(std::string_view text, const std::string& path) {
    std::vector<int> stack;  // the depth at each open bracket or brace
    int base = 0;            // the depth of the innermost open bracket or brace
    int dots = 0;            // dots in the current key or value
    int line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '"' || c == '\'') {
            // A string: basic or literal, single-line or multi-line ("""...""" or '''...''').
            const std::string_view quote = c == '"' ? "\"\"\"" : "'''";
            const bool multi = text.substr(i, 3) == quote;
            const std::string_view close = multi ? quote : quote.substr(0, 1);
            for (i += close.size(); i < text.size(); ++i) {
                if (text[i] == '\n') {
                    if (!multi) break;  // toml++ reports the unterminated string
                    ++line;
                    line_start = i + 1;
                } else if (c == '"' && text[i] == '\\') {
                    // An escape: the next character cannot close the string.
                    if (i + 1 < text.size() && text[i + 1] == '\n') {
                        ++line;
                        line_start = i + 2;
                    }
                    ++i;
                } else if (text.substr(i, close.size()) == close) {
                    i += close.size() - 1;
                    break;
                }
            }
            if (i < text.size() && text[i] == '\n') {
                --i;  // let the newline be counted below
            }
            continue;
        }
        switch (c) {
            case '#':
                while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
                break;
            case '\n':
                ++line;
                line_start = i + 1;
                dots = 0;
                break;
            case '=':
            case ',':
                dots = 0;
                break;
            case '.':
                ++dots;
                break;
            case '[':
            case '{':
                stack.push_back(base);
                base += dots + 1;
                dots = 0;
                break;
            case ']':
            case '}':
                if (!stack.empty()) {
                    base = stack.back();
                    stack.pop_back();
                }
                dots = 0;
                break;
            default:
                break;
        }
        if (base + dots > kMaxNesting) {
            return core::Error(
                core::ErrorKind::kInput,
                core::FileLoc{path, line, static_cast<int>(i - line_start) + 1},
                fmt::format("keys, tables and arrays nested more than {} deep (expected a scene "
                            "such as [warp] steps = [{{ speed = 0.5 }}])",
                            kMaxNesting));
        }
    }
    return std::nullopt;
}

// A string node, or a number where the setting takes one as text (release = 2.1).
std::optional<std::string> TextOf(const Setting& s, const toml::node& node) {
    if (auto text = node.value<std::string>()) return *text;
    if (!s.accepts_number) return std::nullopt;
    if (auto i = node.as_integer()) return fmt::format("{}", i->get());
    if (auto f = node.as_floating_point()) return fmt::format("{}", f->get());
    return std::nullopt;
}

std::optional<Value> ListOf(const Setting& s, const toml::node& node) {
    const toml::array* array = node.as_array();
    if (!array) return std::nullopt;
    std::vector<double> numbers;
    std::vector<std::string> texts;
    for (const toml::node& item : *array) {
        if (s.type == ValueType::kReals) {
            auto v = RealOf(item);
            if (!v) return std::nullopt;
            numbers.push_back(*v);
        } else {
            auto text = item.value<std::string>();
            if (!text) return std::nullopt;
            texts.push_back(*text);
        }
    }
    if (s.type == ValueType::kReals) return Value(std::move(numbers));
    return Value(std::move(texts));
}

// The sections a scene names at its top ("step" is the reference's name for the warp step lists,
// not a table).
std::vector<std::string> SceneSections() {
    std::vector<std::string> tables;
    for (const Section& s : Sections()) {
        if (s.name != "step") tables.emplace_back(s.name);
    }
    return tables;
}

bool IsOneOf(const std::vector<std::string>& names, std::string_view name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

// Edit distance (insertions, deletions, substitutions), for "did you mean" hints.
std::size_t EditDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

// The known key nearest `key` when it is a likely typo (at most 2 edits, fewer than its length),
// else "".
std::string Nearest(std::string_view key, const std::set<std::string>& known) {
    if (key.size() > 64) return "";  // no typo of a key is that long; bounds the work
    std::string best;
    std::size_t best_distance = 3;
    for (const std::string& candidate : known) {
        const std::size_t d = EditDistance(key, candidate);
        if (d < best_distance && d < key.size()) {
            best = candidate;
            best_distance = d;
        }
    }
    return best;
}

}  // namespace

core::Expected<toml::table> ParseToml(std::string_view text, const std::string& path) {
    if (auto deep = CheckNesting(text, path)) return *deep;
    // Debian's toml++ is built with exceptions; they stop here and become an Error value.
    try {
        return toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        return core::Error(core::ErrorKind::kInput,
                           core::FileLoc{path, static_cast<int>(e.source().begin.line),
                                         static_cast<int>(e.source().begin.column)},
                           std::string(e.description()));
    }
}

TomlSpecReader::TomlSpecReader(const std::string& path, RenderSpec* spec,
                               std::vector<Origin>* given, std::optional<std::string> output_base)
    : path_(path),
      base_(std::filesystem::path(path).parent_path().string()),
      output_base_(std::move(output_base)),
      spec_(spec),
      given_(given) {}

core::Error TomlSpecReader::At(const toml::source_region& where, std::string what) const {
    return core::Error(core::ErrorKind::kInput,
                       core::FileLoc{path_, static_cast<int>(where.begin.line),
                                     static_cast<int>(where.begin.column)},
                       std::move(what));
}

core::Expected<void> TomlSpecReader::ReadScene(const toml::table& root) {
    MOCAP_TRY(CheckSections(root));
    MOCAP_TRY(ReadActors(root));
    for (const Section& section : Sections()) {
        if (section.name == "actor" || section.name == "step") continue;
        const toml::table* table = root[section.name].as_table();
        if (!table) continue;
        Target target{spec_, &spec_->actors.front()};
        MOCAP_TRY(ReadTable(*table, section.name, target));
    }
    return {};
}

// Every top-level key is a table of SceneSections().
core::Expected<void> TomlSpecReader::CheckSections(const toml::table& root) const {
    const std::vector<std::string> tables = SceneSections();
    for (const auto& [k, v] : root) {
        const std::string name(k.str());
        if (!IsOneOf(tables, name)) {
            return At(k.source(), fmt::format("unknown section [{}] (expected {})", name,
                                              fmt::join(tables, ", ")));
        }
        if (!v.is_table() && !(name == "actor" && v.is_array())) {
            return At(v.source(), fmt::format("{} must be a table", name));
        }
    }
    return {};
}

// [actor] or [[actor]]: the scene's actors replace the spec's (flags are applied after the
// file, so they land on its first actor).
core::Expected<void> TomlSpecReader::ReadActors(const toml::table& root) {
    std::vector<const toml::table*> tables;
    static const toml::table kEmpty;
    if (const toml::array* many = root["actor"].as_array()) {
        for (const toml::node& n : *many) {
            if (!n.is_table()) return At(n.source(), "[[actor]] must hold tables");
            tables.push_back(n.as_table());
        }
    } else {
        const toml::table* one = root["actor"].as_table();
        tables.push_back(one ? one : &kEmpty);
    }
    if (tables.size() > kMaxActors) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path_, 0, 0},
                           fmt::format("the scene has {} actors (expected at most {})",
                                       tables.size(), kMaxActors));
    }
    spec_->actors.resize(tables.size());
    for (std::size_t i = 0; i < tables.size(); ++i) {
        const std::string name = tables.size() > 1 ? fmt::format("actor {}", i + 1) : "actor";
        MOCAP_TRY(ReadTable(*tables[i], "actor", Target{spec_, &spec_->actors[i]}, name));
    }
    return CheckActors("");
}

// Every actor has its files: a skeleton and a motion, or a BVH.
core::Expected<void> TomlSpecReader::CheckActors(std::string_view where) const {
    for (std::size_t i = 0; i < spec_->actors.size(); ++i) {
        const ActorSpec& actor = spec_->actors[i];
        const bool bvh = bvh::IsBvhPath(actor.skeleton_path);
        if (!actor.skeleton_path.empty() && (!actor.motion_path.empty() || bvh)) continue;
        const std::string name =
            spec_->actors.size() > 1 ? fmt::format("actor {}", i + 1) : "actor";
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path_, 0, 0},
                           fmt::format("{}[{}] needs skeleton = \"...asf\" and motion = "
                                       "\"...amc\", or skeleton = \"...bvh\"",
                                       where, name));
    }
    return {};
}

core::Expected<void> TomlSpecReader::ReadClip(const toml::table* defaults,
                                              const toml::table& clip) {
    if (defaults) MOCAP_TRY(CheckClipKeys(*defaults));
    MOCAP_TRY(CheckClipKeys(clip));
    MOCAP_TRY(ReadClipActors(defaults, clip));
    MOCAP_TRY(ReadClipSections(defaults, clip));
    if (defaults) MOCAP_TRY(ReadClipOutputPath(*defaults));
    return ReadClipOutputPath(clip);
}

// A clip's top level: sections (as in a scene), actor keys, and `output` (a path or a table).
core::Expected<void> TomlSpecReader::CheckClipKeys(const toml::table& layer) const {
    const std::vector<std::string> tables = SceneSections();
    for (const auto& [k, v] : layer) {
        const std::string name(k.str());
        const bool actor_key = std::any_of(Table().begin(), Table().end(), [&](const Setting& s) {
            return s.section == "actor" && s.key == name;
        });
        if (name == "output" && (v.is_string() || v.is_table())) continue;
        if (name == "warp" && v.is_array()) continue;  // the actors' own warp steps
        if (name == "actor" && (v.is_table() || v.is_array())) continue;
        if (IsOneOf(tables, name) && v.is_table()) continue;
        if (actor_key) continue;
        if (IsOneOf(tables, name)) return At(v.source(), fmt::format("{} must be a table", name));
        return At(k.source(), fmt::format("unknown key '{}' (expected an actor's key such as "
                                          "skeleton, motion or scale, output = \"PATH\", or a "
                                          "section: {})",
                                          name, fmt::join(tables, ", ")));
    }
    return {};
}

// The clip's actors: [[clip.actor]] tables, or one. Each reads the defaults' top-level actor
// keys and [defaults.actor], then the clip's top-level actor keys and its own table.
core::Expected<void> TomlSpecReader::ReadClipActors(const toml::table* defaults,
                                                    const toml::table& clip) {
    if (defaults && (*defaults)["actor"].is_array()) {
        return At((*defaults)["actor"].node()->source(),
                  "[defaults] takes one actor table, [defaults.actor], for every actor");
    }
    std::vector<const toml::table*> own;
    if (const toml::array* many = clip["actor"].as_array()) {
        for (const toml::node& n : *many) {
            if (!n.is_table()) return At(n.source(), "[[clip.actor]] must hold tables");
            own.push_back(n.as_table());
        }
    } else {
        own.push_back(clip["actor"].as_table());  // may be null
    }
    if (own.empty() || own.size() > kMaxActors) {
        return At(clip.source(),
                  fmt::format("the clip has {} actors (expected 1 to {})", own.size(), kMaxActors));
    }
    const std::vector<std::string> sections = SceneSections();
    std::vector<std::string> top_extra = sections;
    top_extra.emplace_back("output");
    spec_->actors.resize(own.size());
    for (std::size_t i = 0; i < own.size(); ++i) {
        const Target target{spec_, &spec_->actors[i]};
        const std::string name = own.size() > 1 ? fmt::format("actor {}", i + 1) : "actor";
        // Steps come from the last of the four places that has any.
        std::vector<std::pair<const toml::table*, bool>> layers;  // table, is a top level
        if (defaults) {
            layers.push_back({defaults, true});
            layers.push_back({(*defaults)["actor"].as_table(), false});
        }
        layers.push_back({&clip, true});
        layers.push_back({own[i], false});
        std::size_t steps_from = layers.size();
        for (std::size_t l = 0; l < layers.size(); ++l) {
            if (layers[l].first && (*layers[l].first)["warp"].is_array()) steps_from = l;
        }
        for (std::size_t l = 0; l < layers.size(); ++l) {
            if (!layers[l].first) continue;
            MOCAP_TRY(ReadTable(*layers[l].first, "actor", target, name,
                                layers[l].second ? top_extra : std::vector<std::string>{},
                                l == steps_from));
        }
    }
    return CheckActors("clip ");
}

// The render-wide sections: the defaults' table, then the clip's; [warp] steps from the clip
// when it has any.
core::Expected<void> TomlSpecReader::ReadClipSections(const toml::table* defaults,
                                                      const toml::table& clip) {
    for (const Section& section : Sections()) {
        if (section.name == "actor" || section.name == "step") continue;
        const toml::table* from_defaults =
            defaults ? (*defaults)[section.name].as_table() : nullptr;
        const toml::table* from_clip = clip[section.name].as_table();
        const bool clip_steps = from_clip && from_clip->contains("steps");
        const Target target{spec_, &spec_->actors.front()};
        if (from_defaults) {
            MOCAP_TRY(ReadTable(*from_defaults, section.name, target, "", {}, !clip_steps));
        }
        if (from_clip) MOCAP_TRY(ReadTable(*from_clip, section.name, target));
    }
    return {};
}

// `output = "PATH"` at a clip's top level.
core::Expected<void> TomlSpecReader::ReadClipOutputPath(const toml::table& layer) {
    const toml::node* node = layer.get("output");
    if (!node || !node->is_string()) return {};
    for (const Setting& s : Table()) {
        if (s.section == "output" && s.key == "path") {
            return ApplyNode(s, *node, "output", Target{spec_, &spec_->actors.front()});
        }
    }
    return {};
}

core::Expected<void> TomlSpecReader::ReadTable(const toml::table& table, std::string_view section,
                                               Target target, std::string name,
                                               const std::vector<std::string>& extra, bool steps) {
    if (name.empty()) name = std::string(section);
    std::set<std::string> known(extra.begin(), extra.end());
    const std::string_view steps_key = section == "actor" ? "warp" : "steps";
    if (section == "actor" || section == "warp") {
        known.insert(std::string(steps_key));
        const toml::node* list = table.get(steps_key);
        // At a clip's top level `warp` may be the [warp] section: a table, not steps.
        if (list && steps && !list->is_table())
            MOCAP_TRY(ReadSteps(*list, name, steps_key, target));
    }
    for (const Setting& s : Table()) {
        if (s.section != section || s.key.empty()) continue;
        known.insert(std::string(s.key));
        const toml::node* node = table.get(s.key);
        if (!node) continue;
        MOCAP_TRY(ApplyNode(s, *node, name, target));
    }
    for (const auto& [k, v] : table) {
        if (!known.count(std::string(k.str()))) {
            const std::string near = Nearest(k.str(), known);
            return At(k.source(),
                      fmt::format("unknown key '{}' in [{}]{}", k.str(), name,
                                  near.empty() ? "" : " (did you mean '" + near + "'?)"));
        }
    }
    return {};
}
// `steps = [{ speed = 0.5 }, { reverse = true }, ...]`: each table one step.
core::Expected<void> TomlSpecReader::ReadSteps(const toml::node& node, const std::string& name,
                                               std::string_view key, Target target) {
    const toml::array* list = node.as_array();
    if (!list) {
        return At(node.source(),
                  fmt::format("[{}] {} has the wrong type (expected an array of warp steps "
                              "such as {{ speed = 0.5 }})",
                              name, key));
    }
    for (const toml::node& item : *list) {
        const toml::table* step = item.as_table();
        if (!step || step->size() != 1) {
            return At(item.source(),
                      "a warp step must be a table with one key (expected { speed = 0.25 }, "
                      "{ reverse = true }, { resample = 600 }, { keys = \"0:0,2:1.5\" }, "
                      "{ loop = \"1:2x3\" } or { pingpong = \"0:1\" })");
        }
        // toml++'s iterator holds the key/value pair it yields: keep it alive.
        const auto only = step->begin();
        const toml::key& k = only->first;
        const toml::node& v = only->second;
        const Setting* setting = nullptr;
        for (const Setting& s : Table()) {
            if (s.scope == Scope::kWarpStep && s.key == k.str()) setting = &s;
        }
        if (!setting) {
            return At(k.source(), fmt::format("unknown warp step '{}' (expected speed, reverse, "
                                              "resample, keys, loop or pingpong)",
                                              k.str()));
        }
        MOCAP_TRY(ApplyNode(*setting, v, name, target));
    }
    return {};
}

core::Expected<void> TomlSpecReader::ApplyNode(const Setting& s, const toml::node& node,
                                               const std::string& name, Target target) {
    const int actor = static_cast<int>(target.actor - spec_->actors.data());
    const Origin origin{&s, "", At(node.source(), "").loc(), name, actor};
    auto value = ValueOf(s, node);
    if (!value) return Locate(origin, value.error());
    if (auto ok = s.apply(*value, target); !ok) return Locate(origin, ok.error());
    given_->push_back(origin);
    return {};
}

// The node as the setting's type; errors read after "[section] key".
core::Expected<Value> TomlSpecReader::ValueOf(const Setting& s, const toml::node& node) const {
    auto wrong = [&](const std::string& expected) -> core::Error {
        return core::Error(core::ErrorKind::kInput,
                           fmt::format("has the wrong type (expected {})", expected));
    };
    Value value;
    switch (s.type) {
        case ValueType::kBool:
            if (!node.is_boolean()) return wrong("true or false");
            value = *node.value<bool>();
            break;
        case ValueType::kInt: {
            auto v = IntegerOf(node);
            if (!v) return wrong("an integer");
            value = *v;
            break;
        }
        case ValueType::kReal: {
            auto v = RealOf(node);
            if (!v) return wrong("a number");
            value = *v;
            break;
        }
        case ValueType::kText:
        case ValueType::kPath:
        case ValueType::kEnum: {
            auto text = TextOf(s, node);
            if (!text) return wrong(s.type == ValueType::kEnum ? Expectation(s) : "a string");
            // NULs and control characters: CheckValue, below, for both front ends.
            if (s.type == ValueType::kEnum) return EnumValue(s, *text);
            value = s.type == ValueType::kPath
                        ? Relative(*text, s.section == "output" && s.key == "path")
                        : *text;
            break;
        }
        case ValueType::kReals:
        case ValueType::kTexts: {
            auto list = ListOf(s, node);
            if (!list) return wrong(fmt::format("an array: {}", Expectation(s)));
            value = std::move(*list);
            break;
        }
    }
    MOCAP_TRY(CheckValue(s, value));
    return value;
}

std::string TomlSpecReader::Relative(const std::string& p, bool output) const {
    const std::string& base = output && output_base_ ? *output_base_ : base_;
    namespace fs = std::filesystem;
    return fs::path(p).is_absolute() || base.empty() ? p : (fs::path(base) / p).string();
}

}  // namespace mocap::spec
