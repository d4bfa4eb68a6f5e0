// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The look presets (--look, [look] preset; see LookPreset in spec/render_spec.h): once every
// source is applied, the preset fills in what was not given. What a preset sets:
//              sky      floor checker          limb tint   trail              contacts
//   clean      day      grey                   0.7         none               off
//   studio     studio   low-contrast grey      0.7         none               off
//   report     white    low-contrast light     1.0         root,hands,feet:1  on
// A sky, a floor image or checker colours, an actor's tint or colour, a trail or contacts
// given by a flag or in the scene file is kept.
#pragma once

#include <span>

#include "spec/render_spec.h"
#include "spec/settings_table.h"

namespace mocap::spec {

// The trail a report shows: the root, both hands and both feet over one second.
TrailSpec DefaultTrail();

// Applies spec->figure.preset to the settings `given` does not name.
void ApplyLookPreset(RenderSpec* spec, std::span<const Origin> given);

}  // namespace mocap::spec
