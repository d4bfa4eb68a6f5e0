// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/error.h"

#include <fmt/format.h>

namespace mocap::core {

std::string Error::ToString() const {
    if (!has_loc_) return message_;
    if (loc_.line <= 0) return fmt::format("{}: {}", loc_.file, message_);
    return fmt::format("{}:{}:{}: {}", loc_.file, loc_.line, loc_.column, message_);
}

}  // namespace mocap::core
