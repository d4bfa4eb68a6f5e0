// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/channel.h"

#include <cctype>
#include <string>

namespace mocap::anim {

std::optional<Channel> ParseChannel(std::string_view text) {
    std::string s(text);
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (s == "rx") return Channel::kRx;
    if (s == "ry") return Channel::kRy;
    if (s == "rz") return Channel::kRz;
    if (s == "tx") return Channel::kTx;
    if (s == "ty") return Channel::kTy;
    if (s == "tz") return Channel::kTz;
    if (s == "l") return Channel::kL;
    return std::nullopt;
}

std::string_view ToString(Channel channel) {
    switch (channel) {
        case Channel::kRx:
            return "rx";
        case Channel::kRy:
            return "ry";
        case Channel::kRz:
            return "rz";
        case Channel::kTx:
            return "tx";
        case Channel::kTy:
            return "ty";
        case Channel::kTz:
            return "tz";
        case Channel::kL:
            return "l";
    }
    return "?";
}

}  // namespace mocap::anim
