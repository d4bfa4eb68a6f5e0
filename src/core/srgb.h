// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The sRGB transfer function (IEC 61966-2-1), both ways, on values in 0..1. T is float or
// double; the arithmetic stays in T.
#pragma once

#include <cmath>

namespace mocap::core {

// An sRGB-encoded value to linear light.
template <typename T>
T SrgbToLinear(T encoded) {
    return encoded <= T(0.04045) ? encoded / T(12.92)
                                 : std::pow((encoded + T(0.055)) / T(1.055), T(2.4));
}

// Linear light to its sRGB encoding.
template <typename T>
T LinearToSrgb(T linear) {
    return linear <= T(0.0031308) ? linear * T(12.92)
                                  : T(1.055) * std::pow(linear, T(1) / T(2.4)) - T(0.055);
}

}  // namespace mocap::core
