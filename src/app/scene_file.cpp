// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/scene_file.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <set>

namespace mocap::app {
namespace {

core::Error At(const std::string& file, const toml::source_region& where, std::string what) {
    return core::Error(core::ErrorKind::kInput,
                       core::FileLoc{file, static_cast<int>(where.begin.line),
                                     static_cast<int>(where.begin.column)},
                       std::move(what));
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
            if (auto v = node->value<std::int64_t>()) {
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

    core::Expected<void> ReadVec3(const char* key, const char* flag,
                                  std::optional<math::Vec3>* out) {
        seen_.insert(key);
        const toml::node* node = table_.get(key);
        if (!node || given_(flag)) return {};
        const toml::array* a = node->as_array();
        if (!a || a->size() != 3) return Wrong(*node, key, "an array of 3 numbers");
        math::Vec3 v;
        for (int i = 0; i < 3; ++i) {
            auto x = (*a)[static_cast<std::size_t>(i)].value<double>();
            if (!x) return Wrong(*node, key, "an array of 3 numbers");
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
        if (!(v > 0 || (zero_allowed && v == 0))) {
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
        if (!v) return wrong("a number");
        step.kind = anim::WarpStep::Kind::kSpeed;
        step.speed = *v;
    } else if (k == "reverse") {
        if (value.value<bool>() != true) return wrong("true");
        step.kind = anim::WarpStep::Kind::kReverse;
    } else if (k == "resample") {
        auto v = value.value<std::int64_t>();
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

}  // namespace

core::Expected<void> LoadSceneFile(std::string path,
                                   const std::function<bool(const char* flag)>& given,
                                   RenderCommandOptions* o) {
    // Debian's toml++ is built with exceptions; they stop here and become an Error value.
    toml::table root;
    try {
        root = toml::parse_file(path);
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
            name != "floor" && name != "gl" && name != "warp") {
            return At(path, k.source(),
                      fmt::format("unknown section [{}] (expected actor, output, "
                                  "camera, sky, floor, gl or warp)",
                                  name));
        }
        if (!v.is_table()) return At(path, v.source(), fmt::format("{} must be a table", name));
    }
#define MOCAP_TRY(expr)                   \
    if (auto ok = (expr); !ok) return ok; \
    static_assert(true)
    {
        TableReader r(path, section("actor"), "actor", given);
        std::string skeleton, motion;
        MOCAP_TRY(r.Read("skeleton", nullptr, &skeleton));
        MOCAP_TRY(r.Read("motion", nullptr, &motion));
        if (skeleton.empty() || motion.empty()) {
            return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                               "[actor] needs skeleton = \"...asf\" and motion = \"...amc\"");
        }
        o->asf_path = relative(skeleton);
        o->amc_path = relative(motion);
        MOCAP_TRY(r.ReadOptional("scale", "--scale", false, &o->load.scale));
        MOCAP_TRY(r.Read("source_fps", "--source-fps", &o->load.source_fps));
        MOCAP_TRY(r.Read("ball", "--no-ball", &o->ball));
        MOCAP_TRY(r.Read("ball_bone", "--ball-bone", &o->ball_bone));
        MOCAP_TRY(r.Finish());
    }
    {
        TableReader r(path, section("output"), "output", given);
        std::string out_path;
        MOCAP_TRY(r.Read("path", "--output", &out_path));
        if (!out_path.empty()) o->output_path = relative(out_path);
        MOCAP_TRY(r.Read("width", "--width", &o->width));
        MOCAP_TRY(r.Read("height", "--height", &o->height));
        MOCAP_TRY(r.Read("msaa", "--msaa", &o->msaa));
        MOCAP_TRY(r.Read("shadow_map", "--shadow-map", &o->shadow_map_size));
        MOCAP_TRY(r.ReadOptional("fps", "--fps", false, &o->warp.output_fps));
        std::string frames;
        MOCAP_TRY(r.Read("frames", "--frames", &frames));
        if (!frames.empty() && !given("--frame")) {
            auto range = ParseFrameRange(frames);
            if (!range) return At(path, r.Node("frames")->source(), range.error().message());
            o->frames = *range;
        }
        if (r.Node("frame") && !given("--frame") && !given("--frames")) {
            int frame = 0;
            MOCAP_TRY(r.Read("frame", "--frame", &frame));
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
                return r.Wrong(*r.Node("rig"), "rig", "fit, orbit, follow or lookat");
        }
        MOCAP_TRY(r.Read("azimuth", "--azimuth", &o->camera.azimuth_deg));
        MOCAP_TRY(r.Read("elevation", "--elevation", &o->camera.elevation_deg));
        MOCAP_TRY(r.Read("fov", "--fov", &o->camera.fov_y_deg));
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
        MOCAP_TRY(r.Read("tile", "--floor-tile", &o->floor_tile_m));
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
        std::string outside;
        MOCAP_TRY(r.Read("outside", "--outside", &outside));
        if (outside == "loop")
            o->warp.outside = anim::OutsidePolicy::kLoop;
        else if (outside == "clamp")
            o->warp.outside = anim::OutsidePolicy::kClamp;
        else if (!outside.empty())
            return r.Wrong(*r.Node("outside"), "outside", "clamp or loop");
        MOCAP_TRY(r.Finish());
    }
#undef MOCAP_TRY
    return {};
}

}  // namespace mocap::app
