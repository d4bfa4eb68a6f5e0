// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/error.h"

#include <fmt/format.h>

namespace mocap::core {

std::string Error::ToString() const {
    if (!has_loc_) return message_;
    if (loc_.line <= 0) return fmt::format("{}: {}", loc_.file, message_);
    return fmt::format("{}:{}:{}: {}", loc_.file, loc_.line, loc_.column, message_);
}

std::string OneLine(std::string_view text) {
    std::string line;
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20 || byte == 0x7f) {
            line += fmt::format("\\x{:02x}", byte);
        } else {
            line += c;
        }
    }
    return line;
}

}  // namespace mocap::core
