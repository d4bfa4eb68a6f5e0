// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target: any bytes as a batch manifest (TOML) through the manifest reader, and each
// clip read through the checks run once every source is applied. Must never crash, hang or trip
// a sanitizer; every failure is an Error value (the file's, or a clip's own).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "spec/manifest_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto manifest = mocap::spec::ReadManifestText(text, "batch/fuzz.toml", std::string("out"));
    if (!manifest) return 0;
    for (const mocap::spec::ManifestClip& clip : manifest->clips) {
        if (!clip.error) (void)mocap::spec::CheckGiven(clip.spec, clip.given);
    }
    return 0;
}
