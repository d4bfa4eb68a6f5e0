// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/asf_parser.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <optional>
#include <unordered_map>

#include "acclaim/tokenizer.h"
#include "core/file_io.h"

namespace mocap::acclaim {
namespace {

using anim::Channel;
using anim::RawBone;
using anim::RawSkeleton;
using core::Error;
using core::Expected;

bool IsSectionStart(const Token& t) { return t.is_word() && t.text.front() == ':'; }

// A unit given as a word (`length m`, `mass kg`) rather than a number: it starts with a letter.
bool IsUnitWord(const Token& t) {
    return t.is_word() && std::isalpha(static_cast<unsigned char>(t.text.front())) &&
           !KeywordIs(t.text, "inf") && !KeywordIs(t.text, "nan") && !KeywordIs(t.text, "infinity");
}

// Metres in one `length` unit named by a word, as other exporters write them.
std::optional<double> MetresPerLengthWord(std::string_view word) {
    static constexpr struct {
        std::string_view name;
        double metres;
    } kWords[] = {{"m", 1},
                  {"meter", 1},
                  {"meters", 1},
                  {"metre", 1},
                  {"metres", 1},
                  {"cm", 0.01},
                  {"centimeter", 0.01},
                  {"centimeters", 0.01},
                  {"centimetre", 0.01},
                  {"centimetres", 0.01},
                  {"mm", 0.001},
                  {"millimeter", 0.001},
                  {"millimeters", 0.001},
                  {"in", 0.0254},
                  {"inch", 0.0254},
                  {"inches", 0.0254},
                  {"ft", 0.3048},
                  {"foot", 0.3048},
                  {"feet", 0.3048}};
    for (const auto& w : kWords) {
        if (KeywordIs(word, w.name)) return w.metres;
    }
    return std::nullopt;
}

class AsfParser {
  public:
    AsfParser(std::string_view text, const std::string& filename) : tok_(text, filename) {}

    Expected<RawSkeleton> Parse();

  private:
    Error ErrorAt(const Token& t, std::string message) const {
        return Error(core::ErrorKind::kInput, tok_.Loc(t), std::move(message));
    }
    Error Unexpected(const Token& t, std::string_view expected) const {
        return ErrorAt(t, fmt::format("unexpected {} (expected {})", Describe(t), expected));
    }

    // Skips blank lines; returns the first token of the next non-empty line (not consumed).
    Token PeekLineStart() {
        while (tok_.Peek().kind == Token::Kind::kNewline) tok_.Next();
        return tok_.Peek();
    }
    // Consumes the end of the current line; anything else there is an error.
    Expected<void> ExpectLineEnd(std::string_view after) {
        const Token t = tok_.Next();
        if (t.ends_line()) return {};
        return ErrorAt(
            t, fmt::format("unexpected {} after {} (expected end of line)", Describe(t), after));
    }
    Expected<Token> ExpectWord(std::string_view expected) {
        const Token t = tok_.Next();
        if (!t.is_word()) return Unexpected(t, expected);
        return t;
    }
    Expected<double> ExpectNumber(std::string_view what, bool allow_infinite = false) {
        return NumberAt(tok_, tok_.Next(), what, allow_infinite);
    }
    Expected<math::Vec3> ExpectVec3(std::string_view what) {
        math::Vec3 v;
        for (int i = 0; i < 3; ++i) {
            MOCAP_ASSIGN_OR_RETURN(v[i], ExpectNumber(what));
        }
        return v;
    }
    Expected<math::RotationOrder> ExpectRotationOrder() {
        const Token t = tok_.Next();
        if (t.is_word()) {
            if (auto order = math::ParseRotationOrder(t.text)) return *order;
        }
        return ErrorAt(t,
                       fmt::format("expected a rotation order such as XYZ, found {}", Describe(t)));
    }

    Expected<void> ParseUnits();
    Expected<void> ParseRoot(const Token& section);
    Expected<void> ParseBoneData();
    Expected<void> ParseBone(const Token& begin);
    Expected<void> ParseLimits(RawBone* bone, const Token& keyword);
    Expected<void> ParseHierarchy(const Token& section);
    void SkipSection();

    Tokenizer tok_;
    RawSkeleton raw_;
    std::unordered_map<std::string, int> bone_index_;
    bool seen_root_ = false;
    bool seen_bonedata_ = false;
};

Expected<RawSkeleton> AsfParser::Parse() {
    raw_.root_loc = core::FileLoc{tok_.filename(), 0, 0};
    raw_.root_order = {Channel::kTx, Channel::kTy, Channel::kTz,
                       Channel::kRx, Channel::kRy, Channel::kRz};
    for (;;) {
        const Token t = PeekLineStart();
        if (t.kind == Token::Kind::kEnd) break;
        if (!IsSectionStart(t)) {
            return Unexpected(t,
                              "a section keyword such as :version, :units, :root, :bonedata "
                              "or :hierarchy");
        }
        tok_.Next();
        const std::string_view key = t.text.substr(1);
        if (KeywordIs(key, "version") || KeywordIs(key, "name")) {
            std::string value;
            for (Token w = tok_.Next(); !w.ends_line(); w = tok_.Next()) {
                if (!value.empty()) value += ' ';
                value += w.text;
            }
            (KeywordIs(key, "version") ? raw_.version : raw_.name) = value;
        } else if (KeywordIs(key, "units")) {
            MOCAP_TRY(ParseUnits());
        } else if (KeywordIs(key, "root")) {
            MOCAP_TRY(ParseRoot(t));
        } else if (KeywordIs(key, "bonedata")) {
            MOCAP_TRY(ParseBoneData());
        } else if (KeywordIs(key, "hierarchy")) {
            MOCAP_TRY(ParseHierarchy(t));
        } else {
            SkipSection();  // :documentation, :skin and sections we do not use
        }
    }
    if (!seen_bonedata_) {
        return Error(core::ErrorKind::kInput, core::FileLoc{tok_.filename(), 0, 0},
                     "no :bonedata section (expected an ASF skeleton file)");
    }
    MOCAP_TRY(raw_.Validate());
    return std::move(raw_);
}

void AsfParser::SkipSection() {
    tok_.SkipLine();
    for (;;) {
        const Token t = PeekLineStart();
        if (t.kind == Token::Kind::kEnd || IsSectionStart(t)) return;
        tok_.SkipLine();
    }
}

Expected<void> AsfParser::ParseUnits() {
    MOCAP_TRY(ExpectLineEnd(":units"));
    for (;;) {
        const Token key = PeekLineStart();
        if (key.kind == Token::Kind::kEnd || IsSectionStart(key)) return {};
        tok_.Next();
        if (!key.is_word()) return Unexpected(key, "a unit such as 'length 0.45'");
        const bool is_length = KeywordIs(key.text, "length");
        if ((is_length || KeywordIs(key.text, "mass")) && IsUnitWord(tok_.Peek())) {
            const Token word = tok_.Next();
            if (is_length) {
                const std::optional<double> metres = MetresPerLengthWord(word.text);
                if (!metres) {
                    return ErrorAt(word, fmt::format("unknown length unit {} (expected a number, "
                                                     "or m, cm, mm, in or ft)",
                                                     Quoted(word.text)));
                }
                raw_.length_unit = 0.0254 / *metres;  // one unit is 1/L inch
            }  // a mass word (kg, lb) leaves mass_unit 1: mass does not affect geometry
        } else if (is_length || KeywordIs(key.text, "mass")) {
            MOCAP_ASSIGN_OR_RETURN(const double value,
                                   ExpectNumber(is_length ? "the length unit" : "the mass unit"));
            if (value <= 0) {
                return ErrorAt(key, fmt::format("{} unit {} must be > 0", key.text, value));
            }
            // The length unit L implies a scale of 0.0254 / L metres per unit (see
            // RawSkeleton::DefaultScale), which must be a scale BuildSkeleton accepts.
            const double lo = 0.0254 / anim::kMaxScale, hi = 0.0254 / anim::kMinScale;
            if (is_length && !(value >= lo && value <= hi)) {
                return ErrorAt(
                    key, fmt::format("{} unit {} is out of range (expected {:g} to {:g}, "
                                     "a scale of {:g} to {:g} metres per unit)",
                                     key.text, value, lo, hi, anim::kMinScale, anim::kMaxScale));
            }
            (is_length ? raw_.length_unit : raw_.mass_unit) = value;
        } else if (KeywordIs(key.text, "angle")) {
            MOCAP_ASSIGN_OR_RETURN(const Token unit, ExpectWord("'deg' or 'rad'"));
            const std::string_view u = unit.text;
            if (KeywordIs(u, "deg") || KeywordIs(u, "degree") || KeywordIs(u, "degrees")) {
                raw_.angles_in_degrees = true;
            } else if (KeywordIs(u, "rad") || KeywordIs(u, "radian") || KeywordIs(u, "radians")) {
                raw_.angles_in_degrees = false;
            } else {
                return ErrorAt(
                    unit, fmt::format("unknown angle unit {} (expected deg or rad)", Quoted(u)));
            }
        } else {
            tok_.SkipLine();  // other units (e.g. time) do not affect geometry
            continue;
        }
        MOCAP_TRY(ExpectLineEnd(key.text));
    }
}

Expected<void> AsfParser::ParseRoot(const Token& section) {
    if (seen_root_) return ErrorAt(section, "second :root section (expected only one)");
    seen_root_ = true;
    raw_.root_loc = tok_.Loc(section);
    MOCAP_TRY(ExpectLineEnd(":root"));
    for (;;) {
        const Token key = PeekLineStart();
        if (key.kind == Token::Kind::kEnd || IsSectionStart(key)) return {};
        tok_.Next();
        if (KeywordIs(key.text, "order")) {
            raw_.root_order.clear();
            for (Token w = tok_.Next(); !w.ends_line(); w = tok_.Next()) {
                const auto channel = w.is_word() ? anim::ParseChannel(w.text) : std::nullopt;
                if (!channel || *channel == Channel::kL) {
                    return ErrorAt(w, fmt::format("unknown root channel {} (expected TX TY TZ RX "
                                                  "RY RZ)",
                                                  Describe(w)));
                }
                for (Channel c : raw_.root_order) {
                    if (c == *channel) {
                        return ErrorAt(w, fmt::format("root channel {} listed twice", w.text));
                    }
                }
                raw_.root_order.push_back(*channel);
            }
            continue;
        }
        if (KeywordIs(key.text, "axis")) {
            MOCAP_ASSIGN_OR_RETURN(raw_.root_axis_order, ExpectRotationOrder());
        } else if (KeywordIs(key.text, "position") || KeywordIs(key.text, "orientation")) {
            const bool is_position = KeywordIs(key.text, "position");
            math::Vec3& target = is_position ? raw_.root_position : raw_.root_orientation;
            MOCAP_ASSIGN_OR_RETURN(
                target, ExpectVec3(is_position ? "the root position" : "the root orientation"));
        } else {
            return Unexpected(key, "order, axis, position or orientation in :root");
        }
        MOCAP_TRY(ExpectLineEnd(key.text));
    }
}

Expected<void> AsfParser::ParseBoneData() {
    seen_bonedata_ = true;
    MOCAP_TRY(ExpectLineEnd(":bonedata"));
    for (;;) {
        const Token t = PeekLineStart();
        if (t.kind == Token::Kind::kEnd || IsSectionStart(t)) return {};
        tok_.Next();
        if (!KeywordIs(t.text, "begin")) return Unexpected(t, "'begin' to start a bone");
        MOCAP_TRY(ExpectLineEnd("begin"));
        MOCAP_TRY(ParseBone(t));
    }
}

Expected<void> AsfParser::ParseBone(const Token& begin) {
    if (raw_.bones.size() >= static_cast<std::size_t>(anim::kMaxBones)) {
        return ErrorAt(begin, fmt::format("too many bones (the limit is {})", anim::kMaxBones));
    }
    RawBone bone;
    bone.decl_loc = tok_.Loc(begin);
    bool has_name = false;
    bool has_limits = false;
    for (;;) {
        const Token key = PeekLineStart();
        if (key.kind == Token::Kind::kEnd || IsSectionStart(key)) {
            return ErrorAt(
                key, fmt::format("{} inside the bone block begun at line {} (expected "
                                 "'end')",
                                 key.kind == Token::Kind::kEnd ? "file ends" : "section starts",
                                 begin.line));
        }
        tok_.Next();
        if (!key.is_word()) return Unexpected(key, "a bone keyword");
        if (KeywordIs(key.text, "end")) {
            MOCAP_TRY(ExpectLineEnd("end"));
            break;
        }
        if (KeywordIs(key.text, "id")) {
            const Token v = tok_.Next();
            long long id = 0;
            if (!v.is_word() || !ParseInteger(v.text, &id) || id < 0 || id > 1'000'000'000) {
                return ErrorAt(
                    v, fmt::format("expected a bone id (an integer >= 0), found {}", Describe(v)));
            }
            bone.id = static_cast<int>(id);
        } else if (KeywordIs(key.text, "name")) {
            MOCAP_ASSIGN_OR_RETURN(const Token name, ExpectWord("a bone name"));
            if (has_name) return ErrorAt(key, "second 'name' in one bone");
            has_name = true;
            bone.name = std::string(name.text);
            if (bone.name == "root") {
                return ErrorAt(name, "a bone cannot be named 'root' (the root is implicit)");
            }
            if (bone_index_.count(bone.name)) {
                return ErrorAt(name, fmt::format("duplicate bone {} (expected unique names)",
                                                 Quoted(bone.name)));
            }
        } else if (KeywordIs(key.text, "direction")) {
            MOCAP_ASSIGN_OR_RETURN(bone.direction, ExpectVec3("the bone direction"));
        } else if (KeywordIs(key.text, "length")) {
            const Token at = tok_.Peek();
            MOCAP_ASSIGN_OR_RETURN(const double length, ExpectNumber("the bone length"));
            if (length < 0) {
                return ErrorAt(at,
                               fmt::format("bone length {} is negative (expected >= 0)", length));
            }
            bone.length = length;
        } else if (KeywordIs(key.text, "axis")) {
            MOCAP_ASSIGN_OR_RETURN(bone.axis, ExpectVec3("the bone axis"));
            MOCAP_ASSIGN_OR_RETURN(bone.axis_order, ExpectRotationOrder());
        } else if (KeywordIs(key.text, "dof")) {
            if (!bone.dofs.empty()) return ErrorAt(key, "second 'dof' line in one bone");
            for (Token w = tok_.Next(); !w.ends_line(); w = tok_.Next()) {
                const auto channel = w.is_word() ? anim::ParseChannel(w.text) : std::nullopt;
                if (!channel) {
                    return ErrorAt(w, fmt::format("unknown dof {} (expected rx ry rz tx ty tz l)",
                                                  Describe(w)));
                }
                for (Channel c : bone.dofs) {
                    if (c == *channel) {
                        return ErrorAt(w, fmt::format("dof {} listed twice", w.text));
                    }
                }
                bone.dofs.push_back(*channel);
            }
            continue;  // the line end was consumed
        } else if (KeywordIs(key.text, "limits")) {
            if (has_limits) return ErrorAt(key, "second 'limits' in one bone");
            has_limits = true;
            MOCAP_TRY(ParseLimits(&bone, key));
            continue;  // ParseLimits consumes through the last pair's line end
        } else if (KeywordIs(key.text, "bodymass") || KeywordIs(key.text, "cofmass")) {
            MOCAP_TRY(ExpectNumber(key.text));
        } else {
            return Unexpected(key,
                              "id, name, direction, length, axis, dof, limits, bodymass, "
                              "cofmass or end");
        }
        MOCAP_TRY(ExpectLineEnd(key.text));
    }
    if (!has_name) {
        return Error(core::ErrorKind::kInput, bone.decl_loc,
                     "bone block has no 'name' (expected 'name NAME')");
    }
    bone_index_.emplace(bone.name, static_cast<int>(raw_.bones.size()));
    raw_.bones.push_back(std::move(bone));
    return {};
}

// `limits (lo hi) (lo hi) ...`, one pair per dof, the pairs on one or several lines.
Expected<void> AsfParser::ParseLimits(RawBone* bone, const Token& keyword) {
    const std::size_t wanted = bone->dofs.size();
    if (wanted == 0) {
        return ErrorAt(keyword,
                       "'limits' before 'dof' or in a bone without dofs (expected "
                       "'dof' first)");
    }
    while (bone->limits.size() < wanted) {
        Token open = tok_.Next();
        while (open.kind == Token::Kind::kNewline) open = tok_.Next();
        if (open.kind != Token::Kind::kLParen) {
            return ErrorAt(open, fmt::format("expected '(' to start limit {} of {}, found {}",
                                             bone->limits.size() + 1, wanted, Describe(open)));
        }
        anim::DofLimit limit;
        MOCAP_ASSIGN_OR_RETURN(limit.lo, ExpectNumber("the lower limit", /*allow_infinite=*/true));
        MOCAP_ASSIGN_OR_RETURN(limit.hi, ExpectNumber("the upper limit", /*allow_infinite=*/true));
        const Token close = tok_.Next();
        if (close.kind != Token::Kind::kRParen) {
            return ErrorAt(
                close, fmt::format("expected ')' to close the limit, found {}", Describe(close)));
        }
        bone->limits.push_back(limit);
    }
    return ExpectLineEnd("the last limit");
}

Expected<void> AsfParser::ParseHierarchy(const Token& section) {
    MOCAP_TRY(ExpectLineEnd(":hierarchy"));
    const Token begin = PeekLineStart();
    if (!begin.is_word() || !KeywordIs(begin.text, "begin")) {
        return Unexpected(begin, "'begin' after :hierarchy");
    }
    tok_.Next();
    MOCAP_TRY(ExpectLineEnd("begin"));
    for (;;) {
        const Token parent = PeekLineStart();
        if (parent.kind == Token::Kind::kEnd || IsSectionStart(parent)) {
            return ErrorAt(parent, fmt::format("{} inside :hierarchy begun at line {} (expected "
                                               "'end')",
                                               parent.kind == Token::Kind::kEnd ? "file ends"
                                                                                : "section starts",
                                               section.line));
        }
        tok_.Next();
        if (!parent.is_word()) return Unexpected(parent, "a parent bone name");
        if (KeywordIs(parent.text, "end")) return ExpectLineEnd("end");
        int parent_index = RawBone::kRootParent;
        if (parent.text != "root") {
            const auto it = bone_index_.find(std::string(parent.text));
            if (it == bone_index_.end()) {
                return ErrorAt(parent, fmt::format("unknown bone {} in :hierarchy (expected "
                                                   "'root' or a bone from :bonedata)",
                                                   Quoted(parent.text)));
            }
            parent_index = it->second;
        }
        for (Token child = tok_.Next(); !child.ends_line(); child = tok_.Next()) {
            if (!child.is_word()) return Unexpected(child, "a child bone name");
            if (child.text == "root") {
                return ErrorAt(child, "'root' cannot be a child (expected a bone name)");
            }
            const auto it = bone_index_.find(std::string(child.text));
            if (it == bone_index_.end()) {
                return ErrorAt(child, fmt::format("unknown bone {} in :hierarchy (expected a bone "
                                                  "from :bonedata)",
                                                  Quoted(child.text)));
            }
            RawBone& bone = raw_.bones[it->second];
            if (bone.parent != RawBone::kUnresolvedParent) {
                return ErrorAt(child, fmt::format("bone {} already has a parent (line {}); "
                                                  "expected each bone once as a child",
                                                  Quoted(child.text), bone.parent_loc.line));
            }
            if (it->second == parent_index) {
                return ErrorAt(child, fmt::format("bone {} is its own parent", Quoted(child.text)));
            }
            bone.parent = parent_index;
            bone.parent_loc = tok_.Loc(child);
        }
    }
}

}  // namespace

Expected<anim::RawSkeleton> ParseAsf(std::string_view text, const std::string& filename) {
    return AsfParser(text, filename).Parse();
}

Expected<anim::RawSkeleton> ReadAsfFile(const std::string& path) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path));
    return ParseAsf(text, path);
}

}  // namespace mocap::acclaim
