// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Numbers written as text (flag values, warp specs, frame ranges): the whole text must be the
// number, with nothing before or after it.
#pragma once

#include <charconv>
#include <cmath>
#include <string_view>

namespace mocap::spec {

// A finite number (a leading '+' allowed): "1.5", "-2e3". NaN and infinity are refused.
inline bool ParseFiniteNumber(std::string_view text, double* out) {
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const auto r = std::from_chars(text.data(), text.data() + text.size(), *out);
    return !text.empty() && r.ec == std::errc() && r.ptr == text.data() + text.size() &&
           std::isfinite(*out);
}

// An integer that fits in T, digits with an optional '-' only ("12", "-3").
template <typename T>
bool ParseInteger(std::string_view text, T* out) {
    const auto r = std::from_chars(text.data(), text.data() + text.size(), *out);
    return !text.empty() && r.ec == std::errc() && r.ptr == text.data() + text.size();
}

}  // namespace mocap::spec
