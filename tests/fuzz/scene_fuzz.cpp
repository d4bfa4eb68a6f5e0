// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target: any bytes as a scene file (TOML) through the scene reader and the checks run
// once every source is applied. Must never crash, hang or trip a sanitizer; every failure is an
// Error value.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "spec/scene_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    mocap::spec::RenderSpec spec;
    std::vector<mocap::spec::Origin> given;
    if (mocap::spec::ReadSceneText(text, "scenes/fuzz.toml", &spec, &given)) {
        (void)mocap::spec::CheckGiven(spec, given);
    }
    return 0;
}
