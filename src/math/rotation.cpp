// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "math/rotation.h"

#include <array>
#include <cctype>
#include <cmath>
#include <limits>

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

double NearestEquivalentAngle(double angle, double reference) {
    constexpr double kTwoPi = 2.0 * kPi;
    return angle + kTwoPi * std::round((reference - angle) / kTwoPi);
}

std::array<Vec3, 2> EulerSolutions(const Quat& q, RotationOrder order) {
    const auto axes = AxesOf(order);
    // R = R_c(ec) R_b(eb) R_a(ea) for application order (a, b, c); Eigen's eulerAngles(c, b, a)
    // returns one solution (ec, eb, ea).
    const Vec3 e = q.normalized().toRotationMatrix().eulerAngles(axes[2], axes[1], axes[0]);
    std::array<Vec3, 2> solutions;
    solutions[0][axes[2]] = e[0];
    solutions[0][axes[1]] = e[1];
    solutions[0][axes[0]] = e[2];
    // The other family of the same rotation, for every Tait-Bryan order: (ec + pi, pi - eb,
    // ea + pi). (Pinned by QuaternionToEuler.RoundTripsEveryOrder.)
    solutions[1][axes[2]] = e[0] + kPi;
    solutions[1][axes[1]] = kPi - e[1];
    solutions[1][axes[0]] = e[2] + kPi;
    return solutions;
}

Vec3 ChooseEuler(const Quat& q, RotationOrder order, const Vec3* near) {
    const int middle = AxesOf(order)[1];
    const auto solutions = EulerSolutions(q, order);
    std::array<Vec3, 2> wrapped;
    for (int s = 0; s < 2; ++s) {
        for (int i = 0; i < 3; ++i) {
            wrapped[s][i] = NearestEquivalentAngle(solutions[s][i], near ? (*near)[i] : 0.0);
        }
    }
    if (near) {
        return (wrapped[0] - *near).squaredNorm() <= (wrapped[1] - *near).squaredNorm()
                   ? wrapped[0]
                   : wrapped[1];
    }
    return std::abs(wrapped[0][middle]) <= kPi / 2 + 1e-12 ? wrapped[0] : wrapped[1];
}

namespace {

// Quaternion vector component i (0 = x, 1 = y, 2 = z).
double Component(const Quat& q, int axis) { return q.vec()[axis]; }

// +1 when (second, first, third) is a cyclic order of (x, y, z): then e_second * e_first =
// +e_third as quaternion units; -1 otherwise.
double CrossSign(int first_axis, int second_axis) {
    return (second_axis + 1) % 3 == first_axis ? 1.0 : -1.0;
}

}  // namespace

TwoAxisAngles NearestTwoAxisAngles(const Quat& q, int first_axis, int second_axis) {
    // q(a, b) = (cb + sb e_s)(ca + sa e_f) = cb ca + cb sa e_f + sb ca e_s + eps sb sa e_t, with
    // half angles a, b and e_s e_f = eps e_t. Its dot with q is cb (X.u) + sb (Y.u) for
    // u = (ca, sa), X = (w, q_f), Y = (q_s, eps q_t); maximised by u along the principal
    // eigenvector of X X^T + Y Y^T, then tan b = (Y.u) / (X.u).
    const int third_axis = 3 - first_axis - second_axis;
    const double eps = CrossSign(first_axis, second_axis);
    const double x0 = q.w(), x1 = Component(q, first_axis);
    const double y0 = Component(q, second_axis), y1 = eps * Component(q, third_axis);
    const double m00 = x0 * x0 + y0 * y0;
    const double m11 = x1 * x1 + y1 * y1;
    const double m01 = x0 * x1 + y0 * y1;
    const double half_a = 0.5 * std::atan2(2.0 * m01, m00 - m11);
    const double ca = std::cos(half_a), sa = std::sin(half_a);
    const double half_b = std::atan2(y0 * ca + y1 * sa, x0 * ca + x1 * sa);
    return {2.0 * half_a, 2.0 * half_b};
}

Quat TwoAxisRotation(const TwoAxisAngles& angles, int first_axis, int second_axis) {
    const int third_axis = 3 - first_axis - second_axis;
    const double eps = CrossSign(first_axis, second_axis);
    const double ca = std::cos(0.5 * angles.first), sa = std::sin(0.5 * angles.first);
    const double cb = std::cos(0.5 * angles.second), sb = std::sin(0.5 * angles.second);
    Quat r;
    r.w() = cb * ca;
    r.vec()[first_axis] = cb * sa;
    r.vec()[second_axis] = sb * ca;
    r.vec()[third_axis] = eps * sb * sa;
    return r;
}

Vec3 QuaternionToEulerPrincipal(const Quat& q, RotationOrder order) {
    return ChooseEuler(q, order, nullptr);
}

Vec3 QuaternionToEuler(const Quat& q, RotationOrder order, const Vec3& near) {
    return ChooseEuler(q, order, &near);
}

}  // namespace mocap::math
