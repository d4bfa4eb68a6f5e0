// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "math/rotation.h"

#include <cctype>

namespace mocap::math {

std::array<int, 3> AxesOf(RotationOrder order) {
    switch (order) {
        case RotationOrder::kXYZ:
            return {0, 1, 2};
        case RotationOrder::kXZY:
            return {0, 2, 1};
        case RotationOrder::kYXZ:
            return {1, 0, 2};
        case RotationOrder::kYZX:
            return {1, 2, 0};
        case RotationOrder::kZXY:
            return {2, 0, 1};
        case RotationOrder::kZYX:
            return {2, 1, 0};
    }
    return {0, 1, 2};
}

std::optional<RotationOrder> ParseRotationOrder(std::string_view text) {
    if (text.size() != 3) return std::nullopt;
    char upper[3];
    for (int i = 0; i < 3; ++i) upper[i] = static_cast<char>(std::toupper(text[i]));
    const std::string_view s(upper, 3);
    if (s == "XYZ") return RotationOrder::kXYZ;
    if (s == "XZY") return RotationOrder::kXZY;
    if (s == "YXZ") return RotationOrder::kYXZ;
    if (s == "YZX") return RotationOrder::kYZX;
    if (s == "ZXY") return RotationOrder::kZXY;
    if (s == "ZYX") return RotationOrder::kZYX;
    return std::nullopt;
}

std::string_view ToString(RotationOrder order) {
    switch (order) {
        case RotationOrder::kXYZ:
            return "XYZ";
        case RotationOrder::kXZY:
            return "XZY";
        case RotationOrder::kYXZ:
            return "YXZ";
        case RotationOrder::kYZX:
            return "YZX";
        case RotationOrder::kZXY:
            return "ZXY";
        case RotationOrder::kZYX:
            return "ZYX";
    }
    return "XYZ";
}

Quat EulerToQuaternion(const Vec3& angles_xyz, RotationOrder order) {
    // Column vectors: the axis applied first is the rightmost factor.
    Quat q = Quat::Identity();
    for (int axis : AxesOf(order)) {
        q = Quat(Eigen::AngleAxisd(angles_xyz[axis], Vec3::Unit(axis))) * q;
    }
    return q.normalized();
}

}  // namespace mocap::math
