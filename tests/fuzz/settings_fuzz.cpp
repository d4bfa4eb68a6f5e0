// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target (issue #18): flag vectors and scene texts built from the settings table and a
// dictionary of numbers at the edges of a double (NaN, +-inf, 1e308, denormals, -0, the ranges'
// own ends and their neighbours), through the real front ends (spec::FlagReader on a CLI11
// command, spec::ReadSceneText), CheckGiven, then what a render builds from the spec without GL
// or files: each actor's warp (TimeMap::Build) and ball (BallFlight::Create) on a small clip, the
// placed stage, the camera rig and its view. Invariant: either a clean Error, or a spec whose
// every number is finite and within its setting's range and a stage and view that are finite
// (the view orthonormal, its target at the image centre). A violation aborts (a finding).
#include <fuzzer/FuzzedDataProvider.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "anim/clip.h"
#include "anim/skeleton.h"
#include "scene/camera.h"
#include "scene/framing.h"
#include "scene/stage.h"
#include "spec/flag_reader.h"
#include "spec/scene_reader.h"

namespace {

using mocap::spec::Setting;
using mocap::spec::ValueType;

// Numbers as both front ends may be given them (TOML spells some of them differently: see Toml).
const char* const kNumbers[] = {"nan",
                                "-nan",
                                "inf",
                                "-inf",
                                "+inf",
                                "infinity",
                                "1e308",
                                "-1e308",
                                "1.7976931348623157e308",
                                "1e309",
                                "4.9e-324",
                                "-4.9e-324",
                                "2.2250738585072014e-308",
                                "1e-320",
                                "-0",
                                "-0.0",
                                "0",
                                "0.0",
                                "1",
                                "-1",
                                "0.5",
                                "2",
                                "16",
                                "90",
                                "-90",
                                "180",
                                "64",
                                "8192",
                                "8193",
                                "15",
                                "1e-3",
                                "9.99e-4",
                                "1e-6",
                                "9.99999e-7",
                                "1e6",
                                "1000000.0000001",
                                "-1e6",
                                "1e9",
                                "1e-9",
                                "1e5",
                                "100000.1",
                                "86400",
                                "86400.001",
                                "10368000",
                                "9.2e18",
                                "9223372036854775807",
                                "-9223372036854775808",
                                "1e19",
                                "51",
                                "63",
                                "0.99",
                                "1000",
                                "10",
                                "3.5",
                                "1e300",
                                "-1e300"};

const char* const kTexts[] = {
    "auto",    "never", "2.1",         "252f",           "1e308f",      "nanf",    "0:1",
    "0:1x3",   "1:0",   "0:nan",       "0:inf",          "1e308:1e309", "0:0,1:1", "4x4",
    "#d9603b", "#fff",  "a.png",       "a\tb.png",       "x\x01.png",   "",        "medium",
    "inf",     "-0",    "0:1x1000001", "frames/%04d.png"};

// A number from the dictionary, or now and then any double's text.
std::string Number(FuzzedDataProvider& in) {
    if (in.ConsumeIntegralInRange(0, 7) == 0) {
        const double v = in.ConsumeFloatingPoint<double>();
        char text[64];
        std::snprintf(text, sizeof text, "%.17g", v);
        return text;
    }
    return kNumbers[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kNumbers) - 1)];
}

// The same number as a TOML value: nan, inf, +inf, -inf are TOML's; "infinity" and "-nan" are
// not TOML and are refused by the parser, which is a clean error too.
std::string Toml(const std::string& number) {
    if (number == "-0") return "-0.0";
    return number;
}

std::string Text(FuzzedDataProvider& in) {
    if (in.ConsumeBool()) return Number(in);
    return kTexts[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kTexts) - 1)];
}

// A TOML basic string holding `text` (control characters escaped as \uXXXX, so the text itself,
// not the TOML, is what the reader judges).
std::string Quoted(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20 || byte == 0x7f || c == '"' || c == '\\') {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", byte);
            out += escaped;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// The flags or scene text of the input being run, shown with a finding.
std::string g_input;

[[noreturn]] void Finding(const std::string& what) {
    std::fprintf(stderr, "settings_fuzz: %s, for:\n%s\n", what.c_str(), g_input.c_str());
    std::abort();
}

void ExpectFinite(double v, double lo, double hi, const char* what) {
    if (!std::isfinite(v) || v < lo || v > hi) {
        Finding(std::string(what) + " is " + std::to_string(v) + ", outside its range");
    }
}

void ExpectPoint(const mocap::math::Vec3& p, double limit, const char* what) {
    for (int i = 0; i < 3; ++i) ExpectFinite(p[i], -limit, limit, what);
}

// A one-bone skeleton (the bone holds the ball) and a two-second clip of it walking along x.
struct Tiny {
    mocap::anim::Skeleton skeleton;
    mocap::anim::Clip clip;
};

const Tiny& TinyClip() {
    static const Tiny tiny = [] {
        namespace anim = mocap::anim;
        anim::RawSkeleton raw;
        raw.root_order = {anim::Channel::kTx, anim::Channel::kTy, anim::Channel::kTz,
                          anim::Channel::kRx, anim::Channel::kRy, anim::Channel::kRz};
        anim::RawBone bone;
        bone.name = "rfingers";
        bone.direction = mocap::math::Vec3(0, 1, 0);
        bone.length = 1;
        bone.dofs = {anim::Channel::kRx};
        bone.parent = anim::RawBone::kRootParent;
        raw.bones.push_back(bone);
        auto skeleton = anim::BuildSkeleton(raw, 1.0);
        if (!skeleton) Finding(skeleton.error().ToString());
        anim::RawMotion motion;
        motion.layout = anim::ChannelLayout::Of(raw);
        motion.num_frames = 241;
        for (int f = 0; f < motion.num_frames; ++f) {
            const double t = f / 120.0;
            for (double v : {t, 1.0, 0.0, 0.0, 30 * t, 0.0, 90 * std::sin(3 * t)}) {
                motion.values.push_back(v);
            }
        }
        auto clip = anim::BuildClip(*skeleton, motion);
        if (!clip) Finding(clip.error().ToString());
        return Tiny{std::move(*skeleton), std::move(*clip)};
    }();
    return tiny;
}

// What a render builds from a spec that passed, without GL or files, and the invariants.
void CheckSpec(const mocap::spec::RenderSpec& spec) {
    namespace scene = mocap::scene;
    const double limit = scene::kMaxCoordinateM;
    const Tiny& tiny = TinyClip();
    std::vector<scene::StageActor> actors;
    double fps = 30;
    for (std::size_t i = 0; i < spec.actors.size(); ++i) {
        const mocap::spec::ActorSpec& a = spec.actors[i];
        if (a.load.scale) {
            ExpectFinite(*a.load.scale, mocap::anim::kMinScale, mocap::anim::kMaxScale, "scale");
        }
        if (a.load.source_fps) ExpectFinite(*a.load.source_fps, 1e-3, 1e5, "source_fps");
        if (a.warp.output_fps) ExpectFinite(*a.warp.output_fps, 1e-3, 1e5, "fps");
        if (a.warp.duration_s) ExpectFinite(*a.warp.duration_s, 0, 86400, "duration");
        ExpectPoint(a.ball.params.offset, limit, "ball_offset");
        ExpectPoint(a.look.placement.offset_m, limit, "offset");
        ExpectFinite(a.look.placement.heading_deg, -1e6, 1e6, "heading");
        ExpectFinite(a.look.opacity, 0.01, 1, "opacity");
        if (i == 0) fps = a.warp.output_fps.value_or(30.0);
        for (const mocap::anim::WarpStep& step : a.warp.steps) {
            if (!step.Validate()) Finding("a warp step the table accepted fails Validate()");
        }
        auto map = mocap::anim::TimeMap::Build(a.warp.steps, tiny.clip.duration(), tiny.clip.fps(),
                                               fps, a.warp.outside, a.warp.duration_s);
        if (!map) continue;  // a clean error against this clip
        // As app::ResolveWarp: more frames than an output may have is a clean error.
        if (map->output_duration() * fps + 1 > 10368000) continue;
        scene::StageActor actor(tiny.skeleton, tiny.clip);
        actor.map = std::move(*map);
        actor.frames = actor.map.FrameCount(fps);
        actor.placement = a.look.placement;
        if (a.ball.On() && a.ball.params.bone == "rfingers") {
            if (!a.ball.params.Validate()) Finding("ball parameters the table accepted fail");
            mocap::sim::BallParams params = a.ball.params;
            if (a.ball.release.kind == mocap::spec::ReleaseSpec::Kind::kAt) {
                params.release_s = a.ball.release.at.Seconds(tiny.clip.fps());
            }
            params.never_release = a.ball.release.kind == mocap::spec::ReleaseSpec::Kind::kNever;
            auto flight = mocap::sim::BallFlight::Create(tiny.skeleton, tiny.clip, params);
            if (flight) actor.ball = std::move(*flight);
        }
        actors.push_back(std::move(actor));
    }
    const scene::CameraRig& rig = spec.camera;
    ExpectFinite(rig.azimuth_deg, -1e6, 1e6, "azimuth");
    ExpectFinite(rig.elevation_deg, -1e6, 1e6, "elevation");
    ExpectFinite(rig.fov_y_deg, 5, 120, "fov");
    if (rig.distance_m) ExpectFinite(*rig.distance_m, scene::kMinEyeDistanceM, limit, "distance");
    if (rig.eye) ExpectPoint(*rig.eye, limit, "eye");
    if (rig.target) ExpectPoint(*rig.target, limit, "target");
    ExpectPoint(spec.ghost.offset_m, limit, "ghost offset");
    ExpectFinite(spec.floor.tile_m, 1e-3, 1e6, "floor tile");
    for (double t : spec.output.at_s) ExpectFinite(t, 0, 86400, "at");
    if (actors.empty()) return;
    scene::Stage stage(std::move(actors), fps);
    const scene::Bounds box = stage.PlacedBounds(true);
    ExpectPoint(box.min, 1e12, "stage box");
    ExpectPoint(box.max, 1e12, "stage box");
    scene::FrameScene frame;
    for (int k : {0, stage.frames() / 2, stage.frames() - 1}) {
        stage.Build(std::max(k, 0), &frame);
        for (const auto& c : frame.capsules) {
            if (!c.start.allFinite() || !c.end.allFinite()) Finding("a capsule is not finite");
        }
    }
    if (!scene::CheckRig(rig, box)) return;  // a clean error (eye on a default target)
    const scene::Camera camera = scene::Framing::Plan(stage, rig, 16.0 / 9).At(stage.frames() / 2);
    const Eigen::Matrix4d view = camera.View();
    if (!view.allFinite()) Finding("the view is not finite");
    const Eigen::Matrix3d r = view.topLeftCorner<3, 3>();
    if (!(r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6)) {
        Finding("the view is not orthonormal");
    }
    const Eigen::Vector4d at =
        camera.Projection(16.0 / 9, false) * view * camera.target.homogeneous();
    if (!(at.w() > 0) || std::abs(at.x() / at.w()) > 1e-3 || std::abs(at.y() / at.w()) > 1e-3) {
        Finding("the target is not at the image centre");
    }
}

// The settings one front end may name: those with flags (command line) or keys (scene file).
std::vector<const Setting*> Settings(bool flags) {
    std::vector<const Setting*> out;
    for (const Setting& s : mocap::spec::Table()) {
        const bool named = flags
                               ? !s.LongFlag().empty() && (s.commands & mocap::spec::kRenderCommand)
                               : !s.key.empty() && !s.section.empty();
        if (named) out.push_back(&s);
    }
    return out;
}

std::string Value(FuzzedDataProvider& in, const Setting& s, bool toml) {
    auto number = [&] { return toml ? Toml(Number(in)) : Number(in); };
    switch (s.type) {
        case ValueType::kBool:
            return in.ConsumeBool() ? "true" : "false";
        case ValueType::kInt:
        case ValueType::kReal:
            return number();
        case ValueType::kReals: {
            const int n = s.count > 0 && in.ConsumeIntegralInRange(0, 5) != 0
                              ? s.count
                              : in.ConsumeIntegralInRange(0, 4);
            std::string list;
            for (int i = 0; i < n; ++i) list += (i ? "," : "") + number();
            return toml ? "[" + list + "]" : list;
        }
        case ValueType::kTexts: {
            const std::string a = Text(in), b = Text(in);
            return toml ? "[" + Quoted(a) + ", " + Quoted(b) + "]" : a + "," + b;
        }
        case ValueType::kEnum: {
            const std::string name =
                in.ConsumeBool() && !s.names.empty()
                    ? std::string(
                          s.names[in.ConsumeIntegralInRange<std::size_t>(0, s.names.size() - 1)])
                    : Text(in);
            return toml ? Quoted(name) : name;
        }
        case ValueType::kText:
        case ValueType::kPath:
            if (toml && s.accepts_number && in.ConsumeBool()) return number();
            return toml ? Quoted(Text(in)) : Text(in);
    }
    return "";
}

void FuzzFlags(FuzzedDataProvider& in) {
    static const std::vector<const Setting*> settings = Settings(true);
    std::vector<std::string> args;
    const int n = in.ConsumeIntegralInRange(1, 8);
    for (int i = 0; i < n; ++i) {
        const Setting& s =
            *settings[in.ConsumeIntegralInRange<std::size_t>(0, settings.size() - 1)];
        const std::string flag(s.LongFlag());
        if (s.type == ValueType::kBool) {
            args.push_back(flag);
        } else {
            args.push_back(flag + "=" + Value(in, s, false));
        }
    }
    CLI::App app;
    mocap::spec::FlagReader reader(&app, mocap::spec::kRenderCommand);
    g_input.clear();
    for (const std::string& a : args) g_input += a + "\n";
    std::vector<std::string> reversed(args.rbegin(), args.rend());
    try {
        app.parse(reversed);
    } catch (const CLI::ParseError&) {
        return;  // CLI11's own usage error (a list of the wrong length, a flag twice)
    }
    mocap::spec::RenderSpec spec;
    std::vector<mocap::spec::Origin> given;
    if (!reader.Apply({&spec, &spec.actors.front()}, &given)) return;
    if (!mocap::spec::CheckGiven(spec, given)) return;
    CheckSpec(spec);
}

void FuzzScene(FuzzedDataProvider& in) {
    static const std::vector<const Setting*> settings = Settings(false);
    // Dotted keys only, so that any order of sections is one valid TOML table.
    std::string text = "actor.skeleton = \"a.asf\"\nactor.motion = \"a.amc\"\n";
    const int n = in.ConsumeIntegralInRange(1, 8);
    for (int i = 0; i < n; ++i) {
        const Setting& s =
            *settings[in.ConsumeIntegralInRange<std::size_t>(0, settings.size() - 1)];
        if (s.key == "skeleton" || s.key == "motion") continue;
        if (s.scope == mocap::spec::Scope::kWarpStep) {
            const std::string list = in.ConsumeBool() ? "warp.steps" : "actor.warp";
            text += list + " = [{ " + std::string(s.key) + " = " + Value(in, s, true) + " }]\n";
        } else {
            text += std::string(s.section) + "." + std::string(s.key) + " = " + Value(in, s, true) +
                    "\n";
        }
    }
    g_input = text;
    mocap::spec::RenderSpec spec;
    std::vector<mocap::spec::Origin> given;
    if (!mocap::spec::ReadSceneText(text, "fuzz/s.toml", &spec, &given)) return;
    if (!mocap::spec::CheckGiven(spec, given)) return;
    CheckSpec(spec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    if (in.ConsumeBool()) {
        FuzzFlags(in);
    } else {
        FuzzScene(in);
    }
    return 0;
}
