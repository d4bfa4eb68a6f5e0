// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/scene_file.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include "core/file_io.h"
#include "core/srgb.h"
#include "render/renderer.h"

namespace mocap::app {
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

core::Error At(const std::string& file, const toml::source_region& where, std::string what) {
    return core::Error(core::ErrorKind::kInput,
                       core::FileLoc{file, static_cast<int>(where.begin.line),
                                     static_cast<int>(where.begin.column)},
                       std::move(what));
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

// Reads the keys of one table, checking names and types as it goes.
class TableReader {
  public:
    TableReader(const std::string& file, const toml::table& table, std::string name,
                const std::function<bool(const char*)>& given)
        : file_(file), table_(table), name_(std::move(name)), given_(given) {}

    template <typename T>
    core::Expected<void> Read(const char* key, const char* flag, T* out) {
        seen_.insert(key);
        const toml::node* node = table_.get(key);
        if (!node || (flag && given_(flag))) return {};
        if constexpr (std::is_same_v<T, std::string>) {
            if (auto v = node->value<std::string>()) {
                *out = *v;
                return {};
            }
            return Wrong(*node, key, "a string");
        } else if constexpr (std::is_same_v<T, bool>) {
            if (auto v = node->value<bool>()) {
                *out = *v;
                return {};
            }
            return Wrong(*node, key, "true or false");
        } else if constexpr (std::is_integral_v<T>) {
            if (auto v = IntegerOf(*node)) {
                if (*v < std::numeric_limits<T>::min() || *v > std::numeric_limits<T>::max()) {
                    return At(file_, node->source(),
                              fmt::format("[{}] {} is {} (expected an integer from {} to {})",
                                          name_, key, *v, std::numeric_limits<T>::min(),
                                          std::numeric_limits<T>::max()));
                }
                *out = static_cast<T>(*v);
                return {};
            }
            return Wrong(*node, key, "an integer");
        } else {
            if (auto v = node->value<double>()) {
                *out = *v;
                return {};
            }
            return Wrong(*node, key, "a number");
        }
    }

    // Read() of a number that must lie in [lo, hi] (so, for doubles, finite when the bounds are).
    template <typename T>
    core::Expected<void> ReadInRange(const char* key, const char* flag, T lo, T hi, T* out) {
        T v = *out;
        if (auto ok = Read(key, flag, &v); !ok) return ok;
        if (!(v >= lo && v <= hi)) {
            return At(file_, table_.get(key)->source(),
                      fmt::format("[{}] {} is {} (expected {} from {} to {})", name_, key, v,
                                  std::is_integral_v<T> ? "an integer" : "a number", lo, hi));
        }
        *out = v;
        return {};
    }

    core::Expected<void> ReadVec3(const char* key, const char* flag,
                                  std::optional<math::Vec3>* out) {
        seen_.insert(key);
        const toml::node* node = table_.get(key);
        if (!node || (flag && given_(flag))) return {};
        const toml::array* a = node->as_array();
        if (!a || a->size() != 3) return Wrong(*node, key, "an array of 3 numbers");
        math::Vec3 v;
        for (int i = 0; i < 3; ++i) {
            auto x = (*a)[static_cast<std::size_t>(i)].value<double>();
            if (!x || !std::isfinite(*x)) return Wrong(*node, key, "an array of 3 finite numbers");
            v[i] = *x;
        }
        *out = v;
        return {};
    }

    // A number that stays unset unless the file (and no flag) gives it; it must be > 0, or >= 0
    // when `zero_allowed`.
    core::Expected<void> ReadOptional(const char* key, const char* flag, bool zero_allowed,
                                      std::optional<double>* out) {
        const toml::node* node = Node(key);
        if (!node || given_(flag)) return {};
        double v = 0;
        if (auto ok = Read(key, flag, &v); !ok) return ok;
        if (!(v > 0 || (zero_allowed && v == 0)) || !std::isfinite(v)) {
            return At(file_, node->source(),
                      fmt::format("[{}] {} is {} (expected a number {} 0)", name_, key, v,
                                  zero_allowed ? ">=" : ">"));
        }
        *out = v;
        return {};
    }

    const toml::node* Node(const char* key) {
        seen_.insert(key);
        return table_.get(key);
    }

    // Fails on any key not read.
    core::Expected<void> Finish() const {
        for (const auto& [k, v] : table_) {
            if (!seen_.count(std::string(k.str()))) {
                return At(file_, k.source(),
                          fmt::format("unknown key '{}' in [{}]", k.str(), name_));
            }
        }
        return {};
    }

    core::Error Wrong(const toml::node& node, const char* key, const char* expected) const {
        return At(file_, node.source(),
                  fmt::format("[{}] {} has the wrong type (expected {})", name_, key, expected));
    }
    // A string of the right type but not one of the values `key` takes.
    core::Error Invalid(const char* key, const std::string& value, const char* expected) const {
        return At(file_, table_.get(key)->source(),
                  fmt::format("[{}] {} is \"{}\" (expected {})", name_, key, value, expected));
    }

  private:
    const std::string& file_;
    const toml::table& table_;
    std::string name_;
    const std::function<bool(const char*)>& given_;
    std::set<std::string> seen_;
};

core::Expected<anim::WarpStep> WarpStepFrom(const std::string& file, const toml::node& node) {
    const toml::table* t = node.as_table();
    if (!t || t->size() != 1) {
        return At(file, node.source(),
                  "a warp step is a table with one key: speed, reverse, resample, keys, loop or "
                  "pingpong");
    }
    const toml::key* key_ptr = nullptr;
    const toml::node* value_ptr = nullptr;
    for (const auto& [k_, v_] : *t) {
        key_ptr = &k_;
        value_ptr = &v_;
    }
    const toml::key& key = *key_ptr;
    const toml::node& value = *value_ptr;
    const std::string k(key.str());
    auto wrong = [&](const char* expected) {
        return At(file, value.source(), fmt::format("warp step {} expects {}", k, expected));
    };
    anim::WarpStep step;
    if (k == "speed") {
        auto v = value.value<double>();
        if (!v || !(std::abs(*v) >= 1e-6 && std::abs(*v) <= 1e6)) {
            return wrong("a number k with 1e-6 <= |k| <= 1e6 (negative plays backwards)");
        }
        step.kind = anim::WarpStep::Kind::kSpeed;
        step.speed = *v;
    } else if (k == "reverse") {
        if (value.value<bool>() != true) return wrong("true");
        step.kind = anim::WarpStep::Kind::kReverse;
    } else if (k == "resample") {
        auto v = IntegerOf(value);
        if (!v || *v < 0 || *v > kMaxOutputFrames) return wrong("a frame count");
        step.kind = anim::WarpStep::Kind::kResample;
        step.frames = static_cast<int>(*v);
    } else if (k == "keys" || k == "loop" || k == "pingpong") {
        auto v = value.value<std::string>();
        if (!v) return wrong("a string such as \"0:0,2:1.5\" or \"1:2x2\"");
        auto parsed = k == "keys"
                          ? ParseKeys(*v)
                          : ParseRangeStep(*v, k == "loop" ? anim::WarpStep::Kind::kLoop
                                                           : anim::WarpStep::Kind::kPingPong);
        if (!parsed) return At(file, value.source(), parsed.error().message());
        step = *parsed;
    } else {
        return At(file, key.source(), fmt::format("unknown warp step '{}'", k));
    }
    return step;
}

// "#rrggbb" (sRGB) as a linear albedo.
std::optional<Eigen::Vector3f> ParseColor(const std::string& text) {
    if (text.size() != 7 || text[0] != '#') return std::nullopt;
    Eigen::Vector3f linear;
    for (int c = 0; c < 3; ++c) {
        int v = 0;
        for (int d = 0; d < 2; ++d) {
            const char ch =
                static_cast<char>(std::tolower(static_cast<unsigned char>(text[1 + 2 * c + d])));
            if (ch >= '0' && ch <= '9') {
                v = v * 16 + (ch - '0');
            } else if (ch >= 'a' && ch <= 'f') {
                v = v * 16 + (ch - 'a' + 10);
            } else {
                return std::nullopt;
            }
        }
        linear[c] = core::SrgbToLinear(v / 255.0f);
    }
    return linear;
}

// One actor's table: skeleton and motion (required), the loading and ball keys, its look and
// placement, and its own warp steps. `given` reports the command-line flags that win.
core::Expected<void> ReadActor(const std::string& path, const toml::table& table,
                               const std::string& name,
                               const std::function<bool(const char*)>& given,
                               const std::function<std::string(const std::string&)>& relative,
                               ActorOptions* a) {
#define MOCAP_TRY(expr)                   \
    if (auto ok = (expr); !ok) return ok; \
    static_assert(true)
    TableReader r(path, table, name, given);
    std::string skeleton, motion;
    MOCAP_TRY(r.Read("skeleton", nullptr, &skeleton));
    MOCAP_TRY(r.Read("motion", nullptr, &motion));
    if (skeleton.empty() || motion.empty()) {
        return core::Error(
            core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
            fmt::format("[{}] needs skeleton = \"...asf\" and motion = \"...amc\"", name));
    }
    a->asf_path = relative(skeleton);
    a->amc_path = relative(motion);
    MOCAP_TRY(r.Read("name", nullptr, &a->look.name));
    MOCAP_TRY(r.ReadOptional("scale", "--scale", false, &a->load.scale));
    MOCAP_TRY(r.ReadInRange("source_fps", "--source-fps", 1e-3, 1e5, &a->load.source_fps));
    MOCAP_TRY(r.Read("ball", "--no-ball", &a->ball.enabled));
    MOCAP_TRY(r.Read("ball_bone", "--ball-bone", &a->ball.params.bone));
    MOCAP_TRY(r.ReadInRange("ball_radius", "--ball-radius", 1e-3, 10.0, &a->ball.params.radius_m));
    if (const toml::node* release = r.Node("release"); release && !given("--release")) {
        if (auto number = release->value<double>()) {
            a->ball.release = fmt::format("{}", *number);
        } else if (auto text = release->value<std::string>()) {
            a->ball.release = *text;
        } else {
            return r.Wrong(*release, "release", "seconds, \"252f\", \"auto\" or \"never\"");
        }
    }
    MOCAP_TRY(r.ReadInRange("gravity", "--gravity", 0.0, 1000.0, &a->ball.params.gravity));
    MOCAP_TRY(r.ReadInRange("bounce", "--bounce", 0.0, 0.99, &a->ball.params.restitution));
    std::string color;
    MOCAP_TRY(r.Read("color", nullptr, &color));
    if (!color.empty()) {
        a->look.color = ParseColor(color);
        if (!a->look.color) return r.Invalid("color", color, "\"#rrggbb\"");
    }
    MOCAP_TRY(r.ReadInRange("opacity", nullptr, 0.01f, 1.0f, &a->look.opacity));
    std::optional<math::Vec3> offset;
    MOCAP_TRY(r.ReadVec3("offset", nullptr, &offset));
    if (offset) a->look.placement.offset_m = *offset;
    MOCAP_TRY(r.ReadInRange("heading", nullptr, -1e6, 1e6, &a->look.placement.heading_deg));
    if (const toml::node* steps = r.Node("warp")) {
        const toml::array* list = steps->as_array();
        if (!list) return r.Wrong(*steps, "warp", "an array of warp steps");
        for (const toml::node& n : *list) {
            auto step = WarpStepFrom(path, n);
            if (!step) return step.error();
            a->warp.steps.push_back(*step);
        }
    }
    return r.Finish();
#undef MOCAP_TRY
}

}  // namespace

core::Expected<void> LoadSceneFile(std::string path,
                                   const std::function<bool(const char* flag)>& given,
                                   RenderCommandOptions* o) {
    auto text = core::ReadTextFile(path, kMaxSceneFileBytes);
    if (!text) return text.error();
    return ParseSceneText(*text, std::move(path), given, o);
}

core::Expected<void> ParseSceneText(std::string_view text, std::string path,
                                    const std::function<bool(const char* flag)>& given,
                                    RenderCommandOptions* o) {
    if (auto deep = CheckNesting(text, path)) return *deep;
    // Debian's toml++ is built with exceptions; they stop here and become an Error value.
    toml::table root;
    try {
        root = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        return core::Error(core::ErrorKind::kInput,
                           core::FileLoc{path, static_cast<int>(e.source().begin.line),
                                         static_cast<int>(e.source().begin.column)},
                           std::string(e.description()));
    }
    const std::filesystem::path base = std::filesystem::path(path).parent_path();
    auto relative = [&](const std::string& p) {
        return std::filesystem::path(p).is_absolute() || base.empty() ? p : (base / p).string();
    };
    static const toml::table kEmpty;
    auto section = [&](const char* name) -> const toml::table& {
        const toml::table* t = root[name].as_table();
        return t ? *t : kEmpty;
    };
    for (const auto& [k, v] : root) {
        const std::string name(k.str());
        if (name != "actor" && name != "output" && name != "camera" && name != "sky" &&
            name != "floor" && name != "gl" && name != "warp" && name != "ghost") {
            return At(path, k.source(),
                      fmt::format("unknown section [{}] (expected actor, output, "
                                  "camera, sky, floor, gl, warp or ghost)",
                                  name));
        }
        if (!v.is_table() && !(name == "actor" && v.is_array())) {
            return At(path, v.source(), fmt::format("{} must be a table", name));
        }
    }
#define MOCAP_TRY(expr)                   \
    if (auto ok = (expr); !ok) return ok; \
    static_assert(true)
    {
        // [actor] (one) or [[actor]] (several): the first takes the command line's flags.
        std::vector<const toml::table*> tables;
        if (const toml::array* many = root["actor"].as_array()) {
            for (const toml::node& n : *many) {
                if (!n.is_table()) return At(path, n.source(), "[[actor]] must hold tables");
                tables.push_back(n.as_table());
            }
        } else {
            tables.push_back(&section("actor"));
        }
        if (tables.size() > kMaxSceneActors) {
            return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                               fmt::format("the scene has {} actors (expected at most {})",
                                           tables.size(), kMaxSceneActors));
        }
        const std::function<bool(const char*)> no_flags = [](const char*) { return false; };
        for (std::size_t i = 0; i < tables.size(); ++i) {
            ActorOptions actor;
            if (i == 0) {
                actor.asf_path = o->asf_path;
                actor.load = o->load;
                actor.ball = o->ball;
                actor.look = o->look;
            }
            const std::string name = tables.size() > 1 ? fmt::format("actor {}", i + 1) : "actor";
            MOCAP_TRY(
                ReadActor(path, *tables[i], name, i == 0 ? given : no_flags, relative, &actor));
            if (i == 0) {
                o->asf_path = actor.asf_path;
                o->amc_path = actor.amc_path;
                o->load = actor.load;
                o->ball = actor.ball;
                o->look = actor.look;
                // The first actor's own warp steps come before [warp]'s and the flags'.
                o->warp.steps.insert(o->warp.steps.begin(), actor.warp.steps.begin(),
                                     actor.warp.steps.end());
            } else {
                o->extra_actors.push_back(std::move(actor));
            }
        }
    }
    {
        TableReader r(path, section("ghost"), "ghost", given);
        MOCAP_TRY(r.Read("enabled", "--ghost", &o->ghost));
        std::optional<math::Vec3> offset;
        MOCAP_TRY(r.ReadVec3("offset", "--ghost-offset", &offset));
        if (offset) {
            o->ghost_offset = *offset;
            if (!r.Node("enabled")) o->ghost = true;
        }
        MOCAP_TRY(r.ReadInRange("opacity", nullptr, 0.01f, 1.0f, &o->ghost_opacity));
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("output"), "output", given);
        std::string out_path;
        MOCAP_TRY(r.Read("path", "--output", &out_path));
        if (!out_path.empty()) o->output_path = relative(out_path);
        MOCAP_TRY(r.ReadInRange("width", "--width", 16, 8192, &o->width));
        MOCAP_TRY(r.ReadInRange("height", "--height", 16, 8192, &o->height));
        MOCAP_TRY(r.Read("aa", "--aa", &o->antialiasing));
        if (!render::ParseAntialiasing(o->antialiasing)) {
            return r.Invalid("aa", o->antialiasing, "analytic, msaa2, msaa4, msaa8 or none");
        }
        MOCAP_TRY(r.ReadInRange("shadow_map", "--shadow-map", 64, 8192, &o->shadow_map_size));
        MOCAP_TRY(r.ReadInRange("crf", "--crf", 0, 63, &o->video.crf));
        MOCAP_TRY(r.Read("preset", "--preset", &o->video.preset));
        MOCAP_TRY(r.ReadInRange("gop", "--gop", 0, 100000, &o->video.gop_frames));
        MOCAP_TRY(r.Read("lossless", "--lossless", &o->video.lossless));
        MOCAP_TRY(r.ReadInRange("encoder_threads", "--encoder-threads", 0, 64, &o->video.threads));
        MOCAP_TRY(r.Read("side_by_side", "--side-by-side", &o->side_by_side));
        MOCAP_TRY(r.Read("burn_in", "--burn-in", &o->burn_in));
        std::string sheet;
        MOCAP_TRY(r.Read("contact_sheet", "--contact-sheet", &sheet));
        if (!sheet.empty()) {
            auto layout = ParseSheetLayout(sheet);
            if (!layout) return r.Invalid("contact_sheet", sheet, "\"COLSxROWS\"");
            o->contact_sheet = *layout;
        }
        if (const toml::node* at = r.Node("at"); at && !given("--at")) {
            const toml::array* times = at->as_array();
            if (!times) return r.Wrong(*at, "at", "an array of output times in seconds");
            o->at_s.clear();
            for (const toml::node& t : *times) {
                auto v = t.value<double>();
                if (!v || !std::isfinite(*v)) return r.Wrong(t, "at", "numbers (seconds)");
                o->at_s.push_back(*v);
            }
        }
        if (r.Node("fps") && !given("--fps")) {
            double fps = 0;
            MOCAP_TRY(r.ReadInRange("fps", "--fps", 1e-3, 1e5, &fps));
            o->warp.output_fps = fps;
        }
        std::string frames;
        MOCAP_TRY(r.Read("frames", "--frames", &frames));
        if (!frames.empty() && !given("--frame")) {
            auto range = ParseFrameRange(frames);
            if (!range) return At(path, r.Node("frames")->source(), range.error().message());
            o->frames = *range;
        }
        if (r.Node("frame") && !given("--frame") && !given("--frames")) {
            int frame = 0;
            MOCAP_TRY(r.ReadInRange("frame", "--frame", 0, kMaxOutputFrames, &frame));
            o->still = frame;
        }
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("camera"), "camera", given);
        std::string rig;
        MOCAP_TRY(r.Read("rig", "--camera", &rig));
        using Kind = scene::CameraRig::Kind;
        if (!rig.empty()) {
            if (rig == "fit")
                o->camera.kind = Kind::kFit;
            else if (rig == "orbit")
                o->camera.kind = Kind::kOrbit;
            else if (rig == "follow")
                o->camera.kind = Kind::kFollow;
            else if (rig == "lookat")
                o->camera.kind = Kind::kLookAt;
            else
                return r.Invalid("rig", rig, "fit, orbit, follow or lookat");
        }
        MOCAP_TRY(r.ReadInRange("azimuth", "--azimuth", -1e6, 1e6, &o->camera.azimuth_deg));
        if (r.Node("azimuth")) o->camera.auto_azimuth = false;
        MOCAP_TRY(r.ReadInRange("elevation", "--elevation", -1e6, 1e6, &o->camera.elevation_deg));
        MOCAP_TRY(r.ReadInRange("fov", "--fov", 5.0, 120.0, &o->camera.fov_y_deg));
        MOCAP_TRY(r.ReadOptional("distance", "--distance", false, &o->camera.distance_m));
        MOCAP_TRY(r.ReadVec3("eye", "--eye", &o->camera.eye));
        MOCAP_TRY(r.ReadVec3("target", "--target", &o->camera.target));
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("sky"), "sky", given);
        MOCAP_TRY(r.Read("preset", "--sky", &o->sky));
        std::string image;
        MOCAP_TRY(r.Read("image", "--sky", &image));
        if (!image.empty()) o->sky = relative(image);
        MOCAP_TRY(r.Read("lighting", "--sky-lighting", &o->sky_lighting));
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("floor"), "floor", given);
        std::string image;
        MOCAP_TRY(r.Read("image", "--floor", &image));
        if (!image.empty()) o->floor_image = relative(image);
        MOCAP_TRY(r.ReadInRange("tile", "--floor-tile", 1e-3, 1e6, &o->floor_tile_m));
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("gl"), "gl", given);
        MOCAP_TRY(r.Read("backend", "--gl", &o->gl_backend));
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("warp"), "warp", given);
        if (const toml::node* steps = r.Node("steps")) {
            const toml::array* a = steps->as_array();
            if (!a) return r.Wrong(*steps, "steps", "an array of tables");
            std::vector<anim::WarpStep> from_file;
            for (const toml::node& n : *a) {
                auto step = WarpStepFrom(path, n);
                if (!step) return step.error();
                from_file.push_back(*step);
            }
            o->warp.steps.insert(o->warp.steps.begin(), from_file.begin(), from_file.end());
        }
        MOCAP_TRY(r.ReadOptional("duration", "--duration", true, &o->warp.duration));
        if (o->warp.duration && *o->warp.duration > anim::TimeMap::kMaxOutputSeconds &&
            !given("--duration")) {
            return At(path, r.Node("duration")->source(),
                      fmt::format("[warp] duration is {} s (expected at most {} s: 24 hours)",
                                  *o->warp.duration, anim::TimeMap::kMaxOutputSeconds));
        }
        std::string outside;
        MOCAP_TRY(r.Read("outside", "--outside", &outside));
        if (outside == "loop")
            o->warp.outside = anim::OutsidePolicy::kLoop;
        else if (outside == "clamp")
            o->warp.outside = anim::OutsidePolicy::kClamp;
        else if (!outside.empty())
            return r.Invalid("outside", outside, "clamp or loop");
        MOCAP_TRY(r.Finish());
    }
#undef MOCAP_TRY
    return {};
}

}  // namespace mocap::app
