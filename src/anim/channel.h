// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Motion channels (degrees of freedom) a bone or the root can carry, independent of file format.
#pragma once

#include <optional>
#include <string_view>

namespace mocap::anim {

enum class Channel {
    kRx,  // rotation about the bone's local X (angle)
    kRy,
    kRz,
    kTx,  // translation along the bone's local X (length)
    kTy,
    kTz,
    kL,  // change of the bone's length (length)
};

// Parses "rx", "TX", "l", ... (case-insensitive).
std::optional<Channel> ParseChannel(std::string_view text);
// Lower-case name: "rx", "tx", "l".
std::string_view ToString(Channel channel);

constexpr bool IsRotation(Channel c) {
    return c == Channel::kRx || c == Channel::kRy || c == Channel::kRz;
}
constexpr bool IsTranslation(Channel c) {
    return c == Channel::kTx || c == Channel::kTy || c == Channel::kTz;
}
// 0, 1, 2 for the X, Y, Z channel of either kind; -1 for kL.
constexpr int AxisOf(Channel c) {
    switch (c) {
        case Channel::kRx:
        case Channel::kTx:
            return 0;
        case Channel::kRy:
        case Channel::kTy:
            return 1;
        case Channel::kRz:
        case Channel::kTz:
            return 2;
        case Channel::kL:
            return -1;
    }
    return -1;
}

}  // namespace mocap::anim
