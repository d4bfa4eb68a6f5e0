// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// libFuzzer target: any bytes through the ASF parser, and a skeleton that parses through the
// builder and FK of the rest pose. Must never crash, hang or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "acclaim/asf_parser.h"
#include "anim/forward_kinematics.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    auto raw = mocap::acclaim::ParseAsf(text, "fuzz.asf");
    if (!raw) return 0;
    auto skeleton = mocap::anim::BuildSkeleton(*raw, raw->DefaultScale());
    if (!skeleton) return 0;
    (void)mocap::anim::RestPose(*skeleton);
    return 0;
}
