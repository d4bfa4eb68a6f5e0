// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "spec/look_preset.h"

#include <algorithm>
#include <string_view>

#include "core/srgb.h"

namespace mocap::spec {
namespace {

// Whether the setting [section] key (key "": a flag-only setting of that section, as --sky) was
// given, for actor `actor` when it is an actor setting (-1: any actor).
bool Given(std::span<const Origin> given, std::string_view section, std::string_view key,
           int actor = -1) {
    return std::any_of(given.begin(), given.end(), [&](const Origin& o) {
        const Setting& s = *o.setting;
        return s.section == section && s.key == key &&
               (actor < 0 || s.scope == Scope::kRender || o.actor == actor);
    });
}

Eigen::Vector3f Srgb(float r, float g, float b) {
    return {core::SrgbToLinear(r), core::SrgbToLinear(g), core::SrgbToLinear(b)};
}

struct Preset {
    scene::SkyPreset sky;
    Eigen::Vector3f floor_a, floor_b;
    float tint;
    bool trail, contacts;
};

Preset PresetOf(LookPreset look) {
    const FloorSpec floor;
    const float tint = LookSpec().tint;
    switch (look) {
        case LookPreset::kStudio:
            return {scene::SkyPreset::kStudio,
                    Srgb(0.56f, 0.56f, 0.56f),
                    Srgb(0.52f, 0.52f, 0.52f),
                    tint,
                    false,
                    false};
        case LookPreset::kReport:
            return {scene::SkyPreset::kWhite,
                    Srgb(0.80f, 0.80f, 0.80f),
                    Srgb(0.76f, 0.76f, 0.76f),
                    1.0f,
                    true,
                    true};
        case LookPreset::kClean:
        default:
            return {scene::SkyPreset::kDay, floor.color_a, floor.color_b, tint, false, false};
    }
}

}  // namespace

TrailSpec DefaultTrail() {
    TrailSpec trail;
    trail.bones = {"root", "hands", "feet"};
    return trail;
}

void ApplyLookPreset(RenderSpec* spec, std::span<const Origin> given) {
    const Preset preset = PresetOf(spec->figure.preset);
    const bool sky_given =
        Given(given, "sky", "") || Given(given, "sky", "preset") || Given(given, "sky", "image");
    if (!sky_given) spec->sky.preset = preset.sky;
    if (!Given(given, "floor", "checker_colors") && !Given(given, "floor", "image")) {
        spec->floor.color_a = preset.floor_a;
        spec->floor.color_b = preset.floor_b;
    }
    for (std::size_t i = 0; i < spec->actors.size(); ++i) {
        ActorSpec& a = spec->actors[i];
        // An actor given one colour keeps it whole.
        if (!a.look.color && !Given(given, "actor", "tint", static_cast<int>(i))) {
            a.look.tint = preset.tint;
        }
    }
    if (preset.trail && !Given(given, "look", "trail")) spec->figure.trail = DefaultTrail();
    if (preset.contacts && !Given(given, "look", "contacts")) spec->figure.contacts = true;
}

}  // namespace mocap::spec
