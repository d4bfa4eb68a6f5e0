// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target: any bytes as a scene file (TOML) through the scene reader, with no flags given
// on the command line and then with every flag given (so each key is also skipped). Must never
// crash, hang or trip a sanitizer; every failure is an Error value.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    for (const bool flags_given : {false, true}) {
        mocap::app::RenderCommandOptions options;
        auto given = [flags_given](const char*) { return flags_given; };
        (void)mocap::app::ParseSceneText(text, "scenes/fuzz.toml", given, &options);
    }
    return 0;
}
