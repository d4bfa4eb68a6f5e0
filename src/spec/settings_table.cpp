// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/settings_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "core/srgb.h"
#include "spec/number_text.h"
#include "spec/warp_text.h"

namespace mocap::spec {
namespace {

// ---- Enum names: the only place in src/ where they are spelled. ----

template <typename E>
struct EnumName {
    std::string_view name;
    E value;
};

constexpr EnumName<render::Antialiasing> kAntialiasingNames[] = {
    {"analytic", render::Antialiasing::kAnalytic}, {"msaa2", render::Antialiasing::kMsaa2},
    {"msaa4", render::Antialiasing::kMsaa4},       {"msaa8", render::Antialiasing::kMsaa8},
    {"none", render::Antialiasing::kNone},
};
constexpr EnumName<gl::Backend> kBackendNames[] = {
    {"osmesa", gl::Backend::kOsMesa}, {"egl", gl::Backend::kEgl}, {"auto", gl::Backend::kAuto}};
constexpr EnumName<scene::SkyPreset> kSkyNames[] = {{"day", scene::SkyPreset::kDay},
                                                    {"dusk", scene::SkyPreset::kDusk},
                                                    {"studio", scene::SkyPreset::kStudio},
                                                    {"white", scene::SkyPreset::kWhite}};
constexpr EnumName<LookPreset> kLookNames[] = {{"clean", LookPreset::kClean},
                                               {"studio", LookPreset::kStudio},
                                               {"report", LookPreset::kReport}};
using RigKind = scene::CameraRig::Kind;
constexpr EnumName<RigKind> kRigNames[] = {{"fit", RigKind::kFit},
                                           {"orbit", RigKind::kOrbit},
                                           {"follow", RigKind::kFollow},
                                           {"lookat", RigKind::kLookAt}};
constexpr EnumName<bvh::UpAxis> kUpAxisNames[] = {
    {"auto", bvh::UpAxis::kAuto}, {"y", bvh::UpAxis::kY}, {"z", bvh::UpAxis::kZ}};
constexpr EnumName<anim::OutsidePolicy> kOutsideNames[] = {{"clamp", anim::OutsidePolicy::kClamp},
                                                           {"loop", anim::OutsidePolicy::kLoop}};

template <typename E, std::size_t N>
std::string_view NameIn(const EnumName<E> (&names)[N], E value) {
    for (const auto& n : names) {
        if (n.value == value) return n.name;
    }
    return "?";
}

template <typename E, std::size_t N>
std::vector<std::string_view> NamesOf(const EnumName<E> (&names)[N]) {
    std::vector<std::string_view> out;
    for (const auto& n : names) out.push_back(n.name);
    return out;
}

core::Error DomainError(std::string message) {
    return core::Error(core::ErrorKind::kUsage, std::move(message));
}

// ---- Showing defaults. ----

std::string Show(bool v) { return v ? "true" : "false"; }
std::string Show(int v) { return fmt::format("{}", v); }
std::string Show(double v) { return fmt::format("{}", v); }
std::string Show(float v) { return fmt::format("{}", v); }
std::string Show(const std::string& v) { return v.empty() ? "" : fmt::format("\"{}\"", v); }
std::string Show(const math::Vec3& v) { return fmt::format("[{}, {}, {}]", v.x(), v.y(), v.z()); }
template <typename T>
std::string Show(const std::optional<T>& v) {
    return v ? Show(*v) : "";
}

// The spec's defaults as a Target (the first actor for actor settings).
template <typename F>
std::function<std::string(const RenderSpec&)> ShowField(F ref) {
    return [ref](const RenderSpec& defaults) {
        RenderSpec copy = defaults;
        return Show(ref(Target{&copy, &copy.actors.front()}));
    };
}

// ---- Entry builders: each binds a setting to one field of the spec. ----

struct Place {
    std::string_view section, key, flags, help;
    Scope scope = Scope::kRender;
    unsigned commands = kRenderCommand;
};

Setting Base(const Place& p, ValueType type) {
    Setting s;
    s.section = p.section;
    s.key = p.key;
    s.flags = p.flags;
    s.help = p.help;
    s.type = type;
    s.scope = p.scope;
    s.commands = p.commands;
    return s;
}

template <typename F>
using FieldOf = std::remove_reference_t<std::invoke_result_t<F, Target>>;

template <typename F>
Setting Bool(const Place& p, F ref) {
    Setting s = Base(p, ValueType::kBool);
    s.apply = [ref](const Value& v, Target t) -> core::Expected<void> {
        ref(t) = std::get<bool>(v);
        return {};
    };
    s.show = ShowField(ref);
    return s;
}

// An integer or real field (or an optional one) in [lo, hi].
template <typename F>
Setting Number(const Place& p, double lo, double hi, F ref) {
    using T = FieldOf<F>;
    constexpr bool kInteger = std::is_integral_v<T> || std::is_same_v<T, std::optional<int>>;
    Setting s = Base(p, kInteger ? ValueType::kInt : ValueType::kReal);
    s.lo = lo;
    s.hi = hi;
    s.apply = [ref](const Value& v, Target t) -> core::Expected<void> {
        if constexpr (kInteger) {
            ref(t) = static_cast<int>(std::get<std::int64_t>(v));
        } else if constexpr (std::is_same_v<T, float>) {
            ref(t) = static_cast<float>(std::get<double>(v));
        } else {
            ref(t) = std::get<double>(v);
        }
        return {};
    };
    s.show = ShowField(ref);
    return s;
}

template <typename F>
Setting Text(const Place& p, ValueType type, F ref) {
    Setting s = Base(p, type);
    s.apply = [ref](const Value& v, Target t) -> core::Expected<void> {
        ref(t) = std::get<std::string>(v);
        return {};
    };
    s.show = ShowField(ref);
    return s;
}

template <typename E, std::size_t N, typename F>
Setting Enum(const Place& p, const EnumName<E> (&names)[N], F ref) {
    Setting s = Base(p, ValueType::kEnum);
    s.names = NamesOf(names);
    s.apply = [&names, ref](const Value& v, Target t) -> core::Expected<void> {
        ref(t) = names[std::get<std::int64_t>(v)].value;
        return {};
    };
    s.show = [&names, ref](const RenderSpec& defaults) {
        RenderSpec copy = defaults;
        return fmt::format("\"{}\"", NameIn(names, ref(Target{&copy, &copy.actors.front()})));
    };
    return s;
}

// Three coordinates in metres (a point or an offset), or an optional one.
template <typename F>
Setting Vec3(const Place& p, F ref) {
    Setting s = Base(p, ValueType::kReals);
    s.count = 3;
    s.lo = -scene::kMaxCoordinateM;
    s.hi = scene::kMaxCoordinateM;
    s.value_name = "X,Y,Z";
    s.apply = [ref](const Value& v, Target t) -> core::Expected<void> {
        const auto& xyz = std::get<std::vector<double>>(v);
        ref(t) = math::Vec3(xyz[0], xyz[1], xyz[2]);
        return {};
    };
    s.show = ShowField(ref);
    return s;
}

// A setting with its own text parser (`parse` stores the parsed value or fails in its words).
template <typename Parse>
Setting Parsed(const Place& p, std::string_view value_name, Parse parse) {
    Setting s = Base(p, ValueType::kText);
    s.value_name = value_name;
    s.apply = [parse](const Value& v, Target t) -> core::Expected<void> {
        return parse(std::get<std::string>(v), t);
    };
    return s;
}

// ---- Parsers of text values, in the domain's words. ----

std::optional<Eigen::Vector3f> ParseColor(std::string_view text) {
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

core::Expected<Eigen::Vector3f> ColorFrom(std::string_view text) {
    auto color = ParseColor(text);
    if (!color) {
        return DomainError(fmt::format("colour '{}' is not #rrggbb (e.g. #d9603b)", text));
    }
    return *color;
}

// "BONES[:SECONDS]": comma-separated bone or part names, and the window in source seconds.
core::Expected<TrailSpec> ParseTrail(std::string_view full) {
    TrailSpec trail;
    // Messages quote at most 60 characters of the value.
    const std::string text =
        full.size() > 60 ? fmt::format("{}...", full.substr(0, 57)) : std::string(full);
    std::string_view names = full;
    if (const std::size_t colon = full.rfind(':'); colon != std::string_view::npos) {
        names = full.substr(0, colon);
        const std::string_view seconds = full.substr(colon + 1);
        if (names.find(':') != std::string_view::npos) {
            return DomainError(fmt::format(
                "trail '{}' has more than one window (expected BONES[:SECONDS]: one window, "
                "after the last bone)",
                text));
        }
        if (!ParseFiniteNumber(seconds, &trail.seconds) || trail.seconds <= 0 ||
            trail.seconds > kMaxTrailSeconds) {
            return DomainError(fmt::format(
                "trail '{}': '{}' is not a window in seconds (expected a number above 0 and at "
                "most {})",
                text, seconds.substr(0, 20), kMaxTrailSeconds));
        }
    }
    while (true) {
        const std::size_t comma = names.find(',');
        const std::string_view name = names.substr(0, comma);
        if (name.empty() || name.find_first_not_of(' ') == std::string_view::npos) {
            return DomainError(
                fmt::format("trail '{}' has an empty bone name (expected BONES[:SECONDS], e.g. "
                            "root,hands,feet:1.5)",
                            text));
        }
        trail.bones.emplace_back(name);
        if (comma == std::string_view::npos) break;
        names.remove_prefix(comma + 1);
    }
    if (trail.bones.size() > kMaxTrailBones) {
        return DomainError(fmt::format("trail '{}' names {} bones (at most {})", text,
                                       trail.bones.size(), kMaxTrailBones));
    }
    return trail;
}

core::Expected<void> ApplyRelease(const std::string& text, Target t) {
    ReleaseSpec& r = t.actor->ball.release;
    if (text == "auto") {
        r.kind = ReleaseSpec::Kind::kAuto;
    } else if (text == "never") {
        r.kind = ReleaseSpec::Kind::kNever;
    } else {
        MOCAP_ASSIGN_OR_RETURN(r.at, ParseTimeValue(text, "release"));
        r.kind = ReleaseSpec::Kind::kAt;
    }
    return {};
}

// A warp step from its text (or number), validated in the warp's terms, appended in order.
core::Expected<void> AppendStep(anim::WarpStep step, Target t) {
    MOCAP_TRY(step.Validate());
    t.actor->warp.steps.push_back(std::move(step));
    return {};
}

Setting Step(std::string_view key, std::string_view flags, std::string_view help,
             std::string_view value_name, anim::WarpStep::Kind kind) {
    Setting s = Parsed({"step", key, flags, help, Scope::kWarpStep, kMotionCommands}, value_name,
                       [kind](const std::string& text, Target t) -> core::Expected<void> {
                           MOCAP_ASSIGN_OR_RETURN(anim::WarpStep step, ParseStep(kind, text));
                           return AppendStep(std::move(step), t);
                       });
    return s;
}

std::vector<Setting> ActorSettings() {
    auto actor = [](std::string_view key, std::string_view flags, std::string_view help,
                    unsigned commands = kRenderCommand) {
        return Place{"actor", key, flags, help, Scope::kActor, commands};
    };
    std::vector<Setting> t;
    t.push_back(
        Text(actor("skeleton", "",
                   "The skeleton (.asf), or a BVH (.bvh: skeleton and motion in one); required"),
             ValueType::kPath, [](Target x) -> std::string& { return x.actor->skeleton_path; }));
    t.push_back(Text(actor("motion", "", "The motion (.amc); required with an .asf skeleton"),
                     ValueType::kPath,
                     [](Target x) -> std::string& { return x.actor->motion_path; }));
    t.push_back(Text(actor("name", "", "Name in messages and captions (default: the motion file)"),
                     ValueType::kText,
                     [](Target x) -> std::string& { return x.actor->look.name; }));
    t.push_back(Number(
        actor("scale", "--scale",
              "World metres per file length unit (default 0.0254/L from the ASF's "
              "':units length L'; 1 keeps raw file units)",
              kAllCommands),
        anim::kMinScale, anim::kMaxScale, [](Target x) -> auto& { return x.actor->load.scale; }));
    Setting body_height = Number(
        actor("body_height", "--body-height",
              "Scale the skeleton so that its rest pose stands this tall, in metres (instead of "
              "--scale or the file's units)",
              kAllCommands),
        0.01, 100.0, [](Target x) -> auto& { return x.actor->load.height; });
    body_height.check = [](const RenderSpec& s) -> core::Expected<void> {
        for (const ActorSpec& a : s.actors) {
            if (a.load.scale && a.load.height) {
                return DomainError(
                    "is given with scale, which also sets the skeleton's size (expected one of "
                    "them)");
            }
        }
        return {};
    };
    t.push_back(std::move(body_height));
    t.push_back(Number(
        actor("source_fps", "--source-fps",
              "Frame rate of the motion (default: a BVH's Frame Time; 120 for an AMC, which "
              "stores none: CMU captures at 120)",
              kAllCommands),
        1e-3, 1e5, [](Target x) -> auto& { return x.actor->load.source_fps; }));
    t.push_back(Enum(
        actor("up", "--up",
              "Which axis of a BVH file is up: auto (guessed from the rest pose), y "
              "or z (turned to Y up as it is read)",
              kAllCommands),
        kUpAxisNames, [](Target x) -> auto& { return x.actor->load.up; }));
    t.push_back(Bool(
        actor("", "-q,--quiet", "No warnings, progress or summary line", kAllCommands),
        [](Target x) -> auto& { return x.actor->load.quiet; }));
    const unsigned ball = kRenderCommand | kJointsCommand;
    Setting on = Bool(
        actor("ball", "--ball,!--no-ball",
              "The ball: drawn by render, and added by joints as bone \"ball\" (its "
              "centre); off unless this or another ball setting is given",
              ball),
        [](Target x) -> auto& { return x.actor->ball.enabled; });
    on.show = [](const RenderSpec&) { return std::string("false"); };
    t.push_back(std::move(on));
    // Every other ball setting asks for the ball.
    auto asks = [](Setting s) {
        s.apply = [set = s.apply](const Value& v, Target x) {
            x.actor->ball.configured = true;
            return set(v, x);
        };
        return s;
    };
    t.push_back(asks(Text(
        actor("ball_bone", "--ball-bone",
              "Bone holding the ball (at its middle; default: the right hand found by name)", ball),
        ValueType::kText, [](Target x) -> auto& { return x.actor->ball.params.bone; })));
    t.push_back(asks(Vec3(
        actor("ball_offset", "--ball-offset",
              "Ball offset in metres from the bone's middle, in the bone's frame", ball),
        [](Target x) -> auto& { return x.actor->ball.params.offset; })));
    t.push_back(asks(Number(
        actor("ball_radius", "--ball-radius", "Ball radius in metres", ball), 1e-3,
        sim::kMaxBallRadius, [](Target x) -> auto& { return x.actor->ball.params.radius_m; })));
    Setting release =
        Parsed(actor("release", "--release",
                     "Release at a source time: seconds (2.1) or source frames (252f); auto finds "
                     "it from the hand's motion, never keeps the ball held",
                     ball),
               "T", ApplyRelease);
    release.accepts_number = true;
    release.show = [](const RenderSpec&) { return std::string("\"auto\""); };
    t.push_back(asks(std::move(release)));
    t.push_back(asks(Number(
        actor("gravity", "--gravity", "Gravity in m/s^2 after the release", ball), 0.0,
        sim::kMaxGravity, [](Target x) -> auto& { return x.actor->ball.params.gravity; })));
    t.push_back(asks(Number(
        actor("bounce", "--bounce", "Floor bounce restitution (0: the ball stops where it lands)",
              ball),
        0.0, sim::kMaxRestitution,
        [](Target x) -> auto& { return x.actor->ball.params.restitution; })));
    t.push_back(Parsed(actor("color", "--color",
                             "The whole actor in one colour, #rrggbb (default: a colour per "
                             "actor, its left and right limbs tinted blue and orange)"),
                       "#rrggbb", [](const std::string& text, Target x) -> core::Expected<void> {
                           MOCAP_ASSIGN_OR_RETURN(x.actor->look.color, ColorFrom(text));
                           return {};
                       }));
    Setting tint = Number(
        actor("tint", "--tint",
              "How far left and right limbs go from the actor's colour to blue and orange (0 "
              "none, 1 full; not with a colour given)"),
        0.0, 1.0, [](Target x) -> auto& { return x.actor->look.tint; });
    // A colour makes the whole actor one colour: a tint there would be ignored.
    tint.check = [](const RenderSpec& s) -> core::Expected<void> {
        for (const ActorSpec& a : s.actors) {
            if (a.look.color && a.look.tint != LookSpec().tint) {
                return DomainError(
                    "is given with a colour, which makes the actor one colour (expected one of "
                    "them)");
            }
        }
        return {};
    };
    t.push_back(std::move(tint));
    t.push_back(Number(
        actor("opacity", "", "Opacity; below 1 the actor casts no shadow"), 0.01, 1.0,
        [](Target x) -> auto& { return x.actor->look.opacity; }));
    t.push_back(Vec3(
        actor("offset", "", "Where the actor stands: moved by X,Y,Z metres"),
        [](Target x) -> auto& { return x.actor->look.placement.offset_m; }));
    t.push_back(Number(
        actor("heading", "", "Turned by this many degrees about the vertical"), -1e6, 1e6,
        [](Target x) -> auto& { return x.actor->look.placement.heading_deg; }));
    return t;
}

std::vector<Setting> WarpSettings() {
    using Kind = anim::WarpStep::Kind;
    std::vector<Setting> t;
    t.push_back(Step("speed", "--speed",
                     "Speed factor K: s = K t (0.25 = 4x slower; negative plays backwards)", "K",
                     Kind::kSpeed));
    t.back().accepts_number = true;
    t.push_back(Step("reverse", "--reverse", "Play the clip backwards", "", Kind::kReverse));
    t.back().type = ValueType::kBool;
    t.back().apply = [](const Value& v, Target x) -> core::Expected<void> {
        if (!std::get<bool>(v)) return {};
        anim::WarpStep step;
        step.kind = anim::WarpStep::Kind::kReverse;
        return AppendStep(step, x);
    };
    t.push_back(Step("resample", "--resample", "Exactly N output frames spanning the whole clip",
                     "N", Kind::kResample));
    t.back().accepts_number = true;
    t.push_back(Step("keys", "--keys",
                     "Piecewise-linear map t0:s0,t1:s1,... (seconds; f suffix = frames)", "SPEC",
                     Kind::kKeys));
    t.push_back(Step("loop", "--loop", "Repeat source range A:B, N times (default 2)", "A:B[xN]",
                     Kind::kLoop));
    t.push_back(Step("pingpong", "--pingpong", "Play source range A:B forward then back, N times",
                     "A:B[xN]", Kind::kPingPong));
    const auto first = [](std::string_view section, std::string_view key, std::string_view flags,
                          std::string_view help) {
        return Place{section, key, flags, help, Scope::kFirstActor, kMotionCommands};
    };
    t.push_back(Number(
        first("warp", "duration", "--duration",
              "Output length in seconds (default: what the warps imply)"),
        0.0, anim::TimeMap::kMaxOutputSeconds,
        [](Target x) -> auto& { return x.actor->warp.duration_s; }));
    t.push_back(Enum(
        first("warp", "outside", "--outside",
              "Past the clip's ends: clamp (hold the end frame) or loop"),
        kOutsideNames, [](Target x) -> auto& { return x.actor->warp.outside; }));
    t.push_back(Number(
        first("output", "fps", "--fps",
              "Output frame rate (default: render 30, joints and warp the source's)"),
        1e-3, 1e5, [](Target x) -> auto& { return x.actor->warp.output_fps; }));
    return t;
}

Place Out(std::string_view key, std::string_view flags, std::string_view help) {
    return Place{"output", key, flags, help};
}

std::vector<Setting> OutputSettings() {
    std::vector<Setting> t;
    t.push_back(Text(
        Out("path", "-o,--output",
            "A video (.mp4 .mkv .mov .webm), a frame pattern (frames/%04d.png, "
            "frames/####.png; png jpg tif exr) or one image"),
        ValueType::kPath, [](Target x) -> auto& { return x.render->output.path; }));
    t.push_back(Number(
        Out("width", "--width", "Image width in pixels"), render::kMinImageSize,
        render::kMaxImageSize, [](Target x) -> auto& { return x.render->output.width; }));
    t.push_back(Number(
        Out("height", "--height", "Image height in pixels"), render::kMinImageSize,
        render::kMaxImageSize, [](Target x) -> auto& { return x.render->output.height; }));
    // `frames` before `frame`: a file giving both renders the one frame.
    Place frames = Out("frames", "--frames", "Output frames A:B, half-open, 0-based");
    frames.commands = kRenderCommand | kJointsCommand;
    t.push_back(
        Parsed(frames, "A:B", [](const std::string& text, Target x) -> core::Expected<void> {
            MOCAP_ASSIGN_OR_RETURN(x.render->output.frames, ParseFrameRange(text));
            x.render->output.still.reset();
            return {};
        }));
    t.push_back(Parsed(Out("chunk", "--chunk",
                           "Only part K of N of the frames, cut on key frames (GOPs), 1-based; "
                           "concat joins the parts"),
                       "K/N", [](const std::string& text, Target x) -> core::Expected<void> {
                           MOCAP_ASSIGN_OR_RETURN(x.render->output.chunk, ParseChunk(text));
                           return {};
                       }));
    t.push_back(Number(
        Out("frame", "--frame", "Render only output frame K (0-based)"), 0, kMaxOutputFrames,
        [](Target x) -> auto& { return x.render->output.still; }));
    t.push_back(Enum(
        Out("aa", "--aa",
            "Antialiasing: analytic (each pixel's exact coverage of the capsules), "
            "msaa2/4/8 (hardware multisampling) or none"),
        kAntialiasingNames, [](Target x) -> auto& { return x.render->quality.antialiasing; }));
    t.push_back(Number(
        Out("shadow_map", "--shadow-map", "Shadow map size in texels (fitted to the actors)"),
        render::kMinShadowMap, render::kMaxShadowMap,
        [](Target x) -> auto& { return x.render->quality.shadow_map_size; }));
    Setting crf = Number(
        Out("crf", "--crf",
            "Video quality, constant rate factor (x264 0..51, VP9 0..63; lower "
            "is better)"),
        0, video::kMaxCrf, [](Target x) -> auto& { return x.render->video.crf; });
    crf.check = [](const RenderSpec& s) {
        return video::CheckCrf(s.video.crf, video::IsVp9Path(s.output.path));
    };
    t.push_back(std::move(crf));
    Setting preset = Text(
        Out("preset", "--preset",
            "x264 speed preset (ultrafast ... veryslow; mapped to VP9's "
            "cpu-used)"),
        ValueType::kText, [](Target x) -> auto& { return x.render->video.preset; });
    preset.check = [](const RenderSpec& s) { return video::CheckPreset(s.video.preset); };
    t.push_back(std::move(preset));
    t.push_back(Number(
        Out("gop", "--gop", "Key frame interval in frames (0: 2 seconds of video)"), 0,
        video::kMaxGopFrames, [](Target x) -> auto& { return x.render->video.gop_frames; }));
    Setting lossless = Bool(
        Out("lossless", "--lossless",
            "Lossless video: FFV1 planar RGB in .mkv (decodes to the rendered "
            "bytes)"),
        [](Target x) -> auto& { return x.render->video.lossless; });
    lossless.check = [](const RenderSpec& s) {
        return video::CheckLossless(s.video.lossless, s.output.path);
    };
    t.push_back(std::move(lossless));
    t.push_back(Number(
        Out("encoder_threads", "--encoder-threads",
            "Video encoder threads (0: half the cores; pin it for byte-identical "
            "files across machines)"),
        0, video::kMaxEncoderThreads, [](Target x) -> auto& { return x.render->video.threads; }));
    t.push_back(Bool(
        Out("side_by_side", "--side-by-side",
            "Two viewports in one frame: the unwarped motion | the warped one"),
        [](Target x) -> auto& { return x.render->output.side_by_side; }));
    t.push_back(Bool(
        Out("burn_in", "--burn-in",
            "Caption every frame: clip, output frame and time, source time, warp"),
        [](Target x) -> auto& { return x.render->output.burn_in; }));
    t.push_back(Bool(
        Out("labels", "--labels",
            "Each actor's name above its head (its name key, or the motion file's name)"),
        [](Target x) -> auto& { return x.render->output.labels; }));
    t.push_back(Parsed(Out("contact_sheet", "--contact-sheet",
                           "One image of COLSxROWS evenly spaced frames, captioned with their "
                           "times"),
                       "CxR", [](const std::string& text, Target x) -> core::Expected<void> {
                           MOCAP_ASSIGN_OR_RETURN(x.render->output.contact_sheet,
                                                  ParseSheetLayout(text));
                           return {};
                       }));
    Setting at = Base(Out("at", "--at", "Contact sheet of the frames at these output times (s)"),
                      ValueType::kReals);
    at.lo = 0;
    at.hi = anim::TimeMap::kMaxOutputSeconds;
    at.value_name = "T1,T2,...";
    at.apply = [](const Value& v, Target x) -> core::Expected<void> {
        x.render->output.at_s = std::get<std::vector<double>>(v);
        return {};
    };
    t.push_back(std::move(at));
    t.push_back(Bool(
        Out("", "--json", "Print a JSON summary (frames, seconds, fps per stage, bytes) on stdout"),
        [](Target x) -> auto& { return x.render->output.json; }));
    t.push_back(Bool(
        Out("", "-v,--verbose", "Report the GL renderer and version, and the encoder settings"),
        [](Target x) -> auto& { return x.render->output.verbose; }));
    return t;
}

std::vector<Setting> CameraSettings() {
    auto cam = [](std::string_view key, std::string_view flags, std::string_view help) {
        return Place{"camera", key, flags, help};
    };
    std::vector<Setting> t;
    t.push_back(Enum(
        cam("rig", "--camera",
            "Camera rig: fit (the whole clip), orbit, follow (the root) or lookat"),
        kRigNames, [](Target x) -> auto& { return x.render->camera.kind; }));
    Setting azimuth = Number(
        cam("azimuth", "--azimuth",
            "Degrees from +z (where the actor faces) toward +x; fit picks "
            "a side view of long clips unless given"),
        -1e6, 1e6, [](Target x) -> auto& { return x.render->camera.azimuth_deg; });
    azimuth.apply = [set = azimuth.apply](const Value& v, Target x) {
        x.render->camera.auto_azimuth = false;
        return set(v, x);
    };
    t.push_back(std::move(azimuth));
    t.push_back(Number(
        cam("elevation", "--elevation", "Degrees above the floor"), -1e6, 1e6,
        [](Target x) -> auto& { return x.render->camera.elevation_deg; }));
    t.push_back(Number(
        cam("fov", "--fov", "Vertical field of view in degrees"), 5.0, 120.0,
        [](Target x) -> auto& { return x.render->camera.fov_y_deg; }));
    t.push_back(Number(
        cam("distance", "--distance",
            "Metres from the target (orbit, follow; default: fits the clip)"),
        scene::kMinEyeDistanceM, scene::kMaxCoordinateM,
        [](Target x) -> auto& { return x.render->camera.distance_m; }));
    // A lookat eye on its target is looking nowhere (both given; a default one is checked once
    // the clip's centre is known).
    auto apart = [](const RenderSpec& s) -> core::Expected<void> {
        if (!s.camera.eye || !s.camera.target) return {};
        return scene::CheckRig(s.camera, scene::Bounds{});
    };
    Setting eye = Vec3(
        cam("eye", "--eye", "Camera position in metres (lookat)"),
        [](Target x) -> auto& { return x.render->camera.eye; });
    eye.check = apart;
    t.push_back(std::move(eye));
    Setting target = Vec3(
        cam("target", "--target",
            "Point looked at in metres (orbit, lookat; default: the clip's centre)"),
        [](Target x) -> auto& { return x.render->camera.target; });
    target.check = apart;
    t.push_back(std::move(target));
    return t;
}

std::vector<Setting> LookSettings() {
    auto in = [](std::string_view section, std::string_view key, std::string_view flags,
                 std::string_view help) {
        return Place{section, key, flags, help};
    };
    std::vector<Setting> t;
    t.push_back(Parsed(in("sky", "", "--sky",
                          "Sky: day, dusk, studio, white, an equirectangular image (exr hdr png "
                          "jpg) or a folder of cubemap faces px nx py ny pz nz"),
                       "SKY", [](const std::string& text, Target x) -> core::Expected<void> {
                           for (const auto& n : kSkyNames) {
                               if (n.name == text) {
                                   x.render->sky.preset = n.value;
                                   x.render->sky.image.clear();
                                   return {};
                               }
                           }
                           x.render->sky.image = text;
                           return {};
                       }));
    t.push_back(Enum(
        in("sky", "preset", "", "The analytic sky (when no image is given)"), kSkyNames,
        [](Target x) -> auto& { return x.render->sky.preset; }));
    t.push_back(Text(
        in("sky", "image", "", "An equirectangular image or a folder of cubemap faces instead"),
        ValueType::kPath, [](Target x) -> auto& { return x.render->sky.image; }));
    t.push_back(Enum(
        in("sky", "lighting", "--sky-lighting", "Preset whose sun and ambient light an image sky"),
        kSkyNames, [](Target x) -> auto& { return x.render->sky.lighting; }));
    t.push_back(Text(
        in("floor", "image", "--floor",
           "Floor texture image (png jpg tif), tiled; default a checker"),
        ValueType::kPath, [](Target x) -> auto& { return x.render->floor.image; }));
    t.push_back(Number(
        in("floor", "tile", "--floor-tile", "Floor texture repeat in metres"), 1e-3, 1e6,
        [](Target x) -> auto& { return x.render->floor.tile_m; }));
    Setting checker = Base(in("floor", "checker_colors", "--checker-colors",
                              "The procedural checker's two tones, #rrggbb,#rrggbb"),
                           ValueType::kTexts);
    checker.count = 2;
    checker.value_name = "A,B";
    checker.apply = [](const Value& v, Target x) -> core::Expected<void> {
        const auto& colors = std::get<std::vector<std::string>>(v);
        MOCAP_ASSIGN_OR_RETURN(x.render->floor.color_a, ColorFrom(colors[0]));
        MOCAP_ASSIGN_OR_RETURN(x.render->floor.color_b, ColorFrom(colors[1]));
        return {};
    };
    t.push_back(std::move(checker));
    t.push_back(Enum(
        in("look", "preset", "--look",
           "Look preset: clean (day sky, checker, tinted limbs), studio (grey studio), report "
           "(white background, neutral floor, strong left/right tints, trails and contacts)"),
        kLookNames, [](Target x) -> auto& { return x.render->figure.preset; }));
    Setting trail = Parsed(
        in("look", "trail", "--trail",
           "Trails of these bones over the last SECONDS of source time (default 1): bone names "
           "or root, hands, feet, head, left-hand, right-hand, left-foot, right-foot"),
        "BONES[:SECONDS]", [](const std::string& text, Target x) -> core::Expected<void> {
            MOCAP_ASSIGN_OR_RETURN(x.render->figure.trail, ParseTrail(text));
            return {};
        });
    trail.show = [](const RenderSpec&) { return std::string(); };
    t.push_back(std::move(trail));
    t.push_back(Bool(
        in("look", "contacts", "--contacts",
           "Mark foot contacts on the floor over the trail's window (else the last second): "
           "where a heel or toe is near the floor and nearly still (see the README)"),
        [](Target x) -> auto& { return x.render->figure.contacts; }));
    t.push_back(Enum(
        in("gl", "backend", "--gl", "OpenGL backend: osmesa, egl or auto"), kBackendNames,
        [](Target x) -> auto& { return x.render->quality.backend; }));
    t.push_back(Number(
        in("gl", "render_threads", "--render-threads",
           "Threads rendering frames, each with its own GL context (0: two with llvmpipe on 2+ "
           "cores and no ulimit -v, else one; one for side by side, labels, burn-in or EXR)"),
        0, kMaxRenderThreads, [](Target x) -> auto& { return x.render->quality.render_threads; }));
    t.push_back(Text(
        in("gl", "", "--shader-dir", "Load GLSL from this folder instead of the embedded copies"),
        ValueType::kPath, [](Target x) -> auto& { return x.render->quality.shader_dir; }));
    // `offset` before `enabled`: an offset turns the ghost on unless the file says otherwise.
    Setting offset = Vec3(
        in("ghost", "offset", "--ghost-offset",
           "Move the ghost by X,Y,Z metres (e.g. 1.5,0,0: beside the actor)"),
        [](Target x) -> auto& { return x.render->ghost.offset_m; });
    offset.apply = [set = offset.apply](const Value& v, Target x) {
        x.render->ghost.enabled = true;
        return set(v, x);
    };
    t.push_back(std::move(offset));
    t.push_back(Bool(
        in("ghost", "enabled", "--ghost",
           "Also draw the unwarped motion, translucent, over the warped one"),
        [](Target x) -> auto& { return x.render->ghost.enabled; }));
    t.push_back(Number(
        in("ghost", "opacity", "", "The ghost's opacity"), 0.01, 1.0,
        [](Target x) -> auto& { return x.render->ghost.opacity; }));
    return t;
}

std::vector<Setting> BuildTable() {
    std::vector<Setting> table;
    for (auto part : {ActorSettings, WarpSettings, OutputSettings, CameraSettings, LookSettings}) {
        for (Setting& s : part()) table.push_back(std::move(s));
    }
    return table;
}

}  // namespace

std::string_view Setting::LongFlag() const {
    std::string_view rest = flags;
    while (!rest.empty()) {
        const std::size_t comma = rest.find(',');
        const std::string_view name = rest.substr(0, comma);
        if (name.substr(0, 2) == "--") return name;
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
    }
    return {};
}

std::span<const Setting> Table() {
    static const std::vector<Setting> table = BuildTable();
    return table;
}

std::span<const Section> Sections() {
    static constexpr Section kSections[] = {
        {"actor", "[actor] or [[actor]]: one table per actor (up to 16); flags set the first"},
        {"step", "Warp steps: [warp] steps = [{ speed = 0.25 }, ...], an actor's warp = [...]"},
        {"warp", "[warp]: the first actor's clock"},
        {"output", "[output]"},
        {"camera", "[camera]"},
        {"sky", "[sky]"},
        {"floor", "[floor]"},
        {"look", "[look]: the look preset, trails and contacts"},
        {"gl", "[gl]"},
        {"ghost", "[ghost]: the first actor's unwarped motion, translucent"},
    };
    return kSections;
}

std::string Expectation(const Setting& s) {
    switch (s.type) {
        case ValueType::kBool:
            return "true or false";
        case ValueType::kInt:
            return fmt::format("an integer from {} to {}", s.lo, s.hi);
        case ValueType::kReal:
            return fmt::format("a number from {} to {}", s.lo, s.hi);
        case ValueType::kText:
            return s.value_name.empty() ? "a string" : std::string(s.value_name);
        case ValueType::kPath:
            return "a file name";
        case ValueType::kEnum:
            return fmt::format("one of {}", fmt::join(s.names, ", "));
        case ValueType::kReals:
            return s.count ? fmt::format("{} numbers from {} to {}", s.count, s.lo, s.hi)
                           : fmt::format("numbers from {} to {}", s.lo, s.hi);
        case ValueType::kTexts:
            return fmt::format("{} strings", s.count);
    }
    return "";
}

namespace {

// No NUL in any text: it would cut a name short where the system reads it ("s.toml\0.png"); no
// control character in a file name (a line break, an escape sequence in a terminal).
core::Expected<void> CheckText(const Setting& s, std::string_view text) {
    if (text.find('\0') != std::string_view::npos) {
        return DomainError("has a NUL byte (expected text without \\u0000)");
    }
    if (s.type != ValueType::kPath) return {};
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20 || byte == 0x7f) {
            return DomainError(
                fmt::format("has the control character \\x{:02x} (expected a file "
                            "name without control characters)",
                            byte));
        }
    }
    return {};
}

}  // namespace

core::Expected<void> CheckValue(const Setting& s, const Value& value) {
    auto outside = [&](const std::string& shown) {
        return DomainError(fmt::format("is {} (expected {})", shown, Expectation(s)));
    };
    auto in_range = [&](double v) { return std::isfinite(v) && v >= s.lo && v <= s.hi; };
    switch (s.type) {
        case ValueType::kInt: {
            const std::int64_t v = std::get<std::int64_t>(value);
            if (!in_range(static_cast<double>(v))) return outside(fmt::format("{}", v));
            return {};
        }
        case ValueType::kReal: {
            const double v = std::get<double>(value);
            if (!in_range(v)) return outside(fmt::format("{}", v));
            return {};
        }
        case ValueType::kReals: {
            const auto& v = std::get<std::vector<double>>(value);
            const bool counted = s.count == 0 || static_cast<int>(v.size()) == s.count;
            if (!counted || !std::all_of(v.begin(), v.end(), in_range)) {
                return outside(fmt::format("[{}]", fmt::join(v, ", ")));
            }
            return {};
        }
        case ValueType::kText:
        case ValueType::kPath:
            return CheckText(s, std::get<std::string>(value));
        case ValueType::kTexts: {
            const auto& v = std::get<std::vector<std::string>>(value);
            if (s.count != 0 && static_cast<int>(v.size()) != s.count) {
                return outside(fmt::format("{} strings", v.size()));
            }
            for (const std::string& text : v) MOCAP_TRY(CheckText(s, text));
            return {};
        }
        default:
            return {};
    }
}

core::Expected<Value> EnumValue(const Setting& s, std::string_view text) {
    for (std::size_t i = 0; i < s.names.size(); ++i) {
        if (s.names[i] == text) return Value(static_cast<std::int64_t>(i));
    }
    return DomainError(fmt::format("is \"{}\" (expected {})", text, Expectation(s)));
}

core::Error Locate(const Origin& origin, const core::Error& error) {
    // A range or type complaint reads after the name ("--width is 9000 (...)"); a domain
    // message stands on its own after a colon ("--speed: speed 0 is outside ...").
    // In a scene file a domain message that names the key ("speed 0 is outside ...") follows
    // the table's name alone. A value quoted in the message may hold control characters (a
    // line break, a NUL): they are shown as \xNN, so the error stays one line.
    const std::string message = core::OneLine(error.message());
    const bool follows_name = message.rfind("is ", 0) == 0 || message.rfind("has ", 0) == 0;
    const std::string glue = follows_name ? " " : ": ";
    if (!origin.flag.empty()) {
        return core::Error(core::ErrorKind::kUsage, origin.flag + glue + message);
    }
    const Setting& s = *origin.setting;
    const std::string table = origin.table.empty() ? std::string(s.section) : origin.table;
    const std::string key(s.key);
    const bool names_key = message.rfind(key + " ", 0) == 0 || message.rfind(key + ":", 0) == 0;
    const std::string text = names_key ? fmt::format("[{}] {}", table, message)
                                       : fmt::format("[{}] {}{}{}", table, key, glue, message);
    return core::Error(core::ErrorKind::kInput, origin.loc, text);
}

core::Error LocateBlame(const core::Error& error, const Blame& blame,
                        std::span<const Origin> given) {
    int steps = 0;  // warp steps of blame.actor seen so far, in the order they were applied
    const Origin* found = nullptr;
    for (const Origin& origin : given) {
        const Setting& s = *origin.setting;
        const bool actor_setting = s.scope != Scope::kRender;
        if (actor_setting && origin.actor != blame.actor) continue;
        if (blame.key.empty()) {
            if (s.scope == Scope::kWarpStep && steps++ == blame.step) found = &origin;
        } else if (s.key == blame.key) {
            found = &origin;  // the last source wins, as when it was applied
        }
    }
    return found ? Locate(*found, error) : error;
}

core::Expected<void> CheckGiven(const RenderSpec& spec, std::span<const Origin> given) {
    for (const Origin& origin : given) {
        if (!origin.setting->check) continue;
        if (auto ok = origin.setting->check(spec); !ok) return Locate(origin, ok.error());
    }
    return {};
}

std::string_view Name(gl::Backend value) { return NameIn(kBackendNames, value); }

std::optional<render::Antialiasing> AntialiasingNamed(std::string_view name) {
    for (const auto& n : kAntialiasingNames) {
        if (n.name == name) return n.value;
    }
    return std::nullopt;
}

}  // namespace mocap::spec
