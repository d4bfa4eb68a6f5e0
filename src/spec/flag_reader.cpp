// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/flag_reader.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "spec/number_text.h"

namespace mocap::spec {
namespace {

std::string GroupTitle(const Setting& s) {
    static const std::map<std::string_view, std::string_view> kTitles = {
        {"actor", "Actor (with a scene file: its first actor)"},
        {"step", "Time warp (steps apply in command-line order)"},
        {"warp", "Clock"},
        {"output", "Output"},
        {"camera", "Camera"},
        {"sky", "Sky"},
        {"floor", "Floor"},
        {"look", "Look (presets, trails, contacts)"},
        {"gl", "OpenGL"},
        {"ghost", "Ghost"},
    };
    const auto it = kTitles.find(s.section);
    return std::string(it == kTitles.end() ? s.section : it->second);
}

std::string TypeName(const Setting& s) {
    if (!s.value_name.empty()) return std::string(s.value_name);
    switch (s.type) {
        case ValueType::kInt:
            return "INT";
        case ValueType::kReal:
            return "NUMBER";
        case ValueType::kPath:
            return "PATH";
        case ValueType::kEnum:
            return fmt::format("{{{}}}", fmt::join(s.names, ","));
        default:
            return "TEXT";
    }
}

// `text` as a finite number, whole when `integer` (a whole real such as "640.0" included, as a
// scene file may give it).
bool ParseNumber(const std::string& text, bool integer, Value* out) {
    std::int64_t whole = 0;
    if (integer && ParseInteger(text, &whole)) {
        *out = whole;
        return true;
    }
    double real = 0;
    if (!ParseFiniteNumber(text, &real)) return false;
    if (!integer) {
        *out = real;
        return true;
    }
    if (real != std::floor(real) || !(std::abs(real) < 9.2e18)) return false;
    *out = static_cast<std::int64_t>(real);
    return true;
}

core::Error NotA(const std::string& text, const Setting& s) {
    return core::Error(core::ErrorKind::kUsage,
                       fmt::format("is '{}' (expected {})", text, Expectation(s)));
}

}  // namespace

FlagReader::FlagReader(CLI::App* cmd, Command command, std::span<const std::string_view> except) {
    std::map<std::string, CLI::App*> groups;
    const RenderSpec defaults;
    for (const Setting& s : Table()) {
        if (s.flags.empty() || !(s.commands & command)) continue;
        auto named = [&](std::string_view name) { return name == s.key || name == s.LongFlag(); };
        if (std::any_of(except.begin(), except.end(), named)) continue;
        const std::string title = GroupTitle(s);
        CLI::App*& group = groups[title];
        if (!group) group = cmd->add_option_group(title);
        if (s.scope == Scope::kWarpStep) steps_ = group;
        const std::string names(s.flags);
        const std::string shown = s.show && s.type != ValueType::kBool ? s.show(defaults) : "";
        const std::string help =
            shown.empty() ? std::string(s.help) : fmt::format("{} (default {})", s.help, shown);
        CLI::Option* option = nullptr;
        if (s.type == ValueType::kBool) {
            option = group->add_flag(names)->description(help);
        } else {
            option = group->add_option(names)->description(help)->type_name(TypeName(s));
            if (s.type == ValueType::kReals || s.type == ValueType::kTexts) {
                option->delimiter(',');
                if (s.count > 0) {
                    option->expected(s.count);
                } else {
                    option->expected(1, 1 << 20);
                }
            }
        }
        // Steps add up; a scalar given twice keeps the last; a fixed-size list (X,Y,Z) must come
        // once with exactly its count of values.
        const bool fixed_list = s.count > 0;
        option->multi_option_policy(s.scope == Scope::kWarpStep ? CLI::MultiOptionPolicy::TakeAll
                                    : fixed_list                ? CLI::MultiOptionPolicy::Throw
                                                                : CLI::MultiOptionPolicy::TakeLast);
        bound_.push_back({&s, option});
    }
}

core::Expected<Value> FlagReader::ValueOf(const Bound& bound, std::size_t occurrence) const {
    const Setting& s = *bound.setting;
    const std::vector<std::string>& results = bound.option->results();
    if (results.empty()) return core::Error(core::ErrorKind::kUsage, "no value");
    // Scalars: the given occurrence (steps) or the last.
    const std::size_t at = std::min(occurrence, results.size() - 1);
    const std::string& text = results[at];
    Value value;
    switch (s.type) {
        case ValueType::kBool: {
            // CLI11 gives a flag's own "true"/"false" (a negated flag's "false"), or the text
            // of --flag=VALUE.
            static const std::set<std::string> kTrue = {"true", "1", "on", "yes"};
            static const std::set<std::string> kFalse = {"false", "0", "-1", "off", "no"};
            if (!kTrue.count(text) && !kFalse.count(text)) return NotA(text, s);
            value = kTrue.count(text) > 0;
            break;
        }
        case ValueType::kInt:
        case ValueType::kReal:
            if (!ParseNumber(text, s.type == ValueType::kInt, &value)) return NotA(text, s);
            break;
        case ValueType::kText:
        case ValueType::kPath:
            value = text;
            break;
        case ValueType::kEnum:
            return EnumValue(s, text);
        // Lists come once (fixed counts) or add up (--at): all the values given.
        case ValueType::kReals: {
            std::vector<double> numbers;
            for (const std::string& item : results) {
                double v = 0;
                if (!ParseFiniteNumber(item, &v)) return NotA(item, s);
                numbers.push_back(v);
            }
            value = std::move(numbers);
            break;
        }
        case ValueType::kTexts:
            value = results;
            break;
    }
    MOCAP_TRY(CheckValue(s, value));
    return value;
}

core::Expected<void> FlagReader::ForEachGiven(
    const std::function<core::Expected<void>(const Bound&, std::size_t)>& visit) const {
    for (const Bound& b : bound_) {
        if (b.setting->scope == Scope::kWarpStep || b.option->count() == 0) continue;
        MOCAP_TRY(visit(b, b.option->results().size() - 1));
    }
    if (!steps_) return {};
    // parse_order() lists each occurrence of each option; results() holds their values in order.
    std::map<const CLI::Option*, std::size_t> seen;
    for (const CLI::Option* option : steps_->parse_order()) {
        for (const Bound& b : bound_) {
            if (b.option == option) MOCAP_TRY(visit(b, seen[option]++));
        }
    }
    return {};
}

core::Expected<void> FlagReader::Apply(Target target, std::vector<Origin>* given) const {
    return ForEachGiven([&](const Bound& b, std::size_t occurrence) -> core::Expected<void> {
        const Setting& s = *b.setting;
        CHECK(s.scope != Scope::kRender || target.render != nullptr);
        Origin origin{&s, std::string(s.LongFlag()), {}, {}, 0};
        auto value = ValueOf(b, occurrence);
        if (!value) return Locate(origin, value.error());
        if (auto ok = s.apply(*value, target); !ok) return Locate(origin, ok.error());
        given->push_back(std::move(origin));
        return {};
    });
}

std::string FlagReader::GivenText() const {
    std::string text;
    (void)ForEachGiven([&](const Bound& b, std::size_t occurrence) -> core::Expected<void> {
        const Setting& s = *b.setting;
        if (s.key.empty()) return {};  // -q, -v, --json: how it reports, not what
        const std::vector<std::string>& results = b.option->results();
        const bool list = s.type == ValueType::kReals || s.type == ValueType::kTexts;
        const std::vector<std::string> values =
            list ? results : std::vector<std::string>{results[occurrence]};
        text +=
            fmt::format("{}{}={}", text.empty() ? "" : " ", s.LongFlag(), fmt::join(values, ","));
        return {};
    });
    return text;
}

core::Expected<ActorSpec> FlagReader::ReadActor() const {
    ActorSpec actor;
    std::vector<Origin> given;
    MOCAP_TRY(Apply({nullptr, &actor}, &given));
    return actor;
}

}  // namespace mocap::spec
