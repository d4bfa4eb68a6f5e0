// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Rotation conventions shared by the whole project (column vectors, right-handed, radians).
//
// An Euler rotation order names the axes in the order they are applied. For order XYZ and angles
// (x, y, z) about the X, Y and Z axes, R = Rz(z) * Ry(y) * Rx(x): x is applied first. This is the
// Acclaim ASF convention for both a bone's `axis` and its motion channels.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace mocap::math {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

inline constexpr double kPi = 3.14159265358979323846;

constexpr double DegToRad(double degrees) { return degrees * (kPi / 180.0); }
constexpr double RadToDeg(double radians) { return radians * (180.0 / kPi); }

enum class RotationOrder { kXYZ, kXZY, kYXZ, kYZX, kZXY, kZYX };

// The axes (0 = X, 1 = Y, 2 = Z) in application order: kXYZ -> {0, 1, 2}.
std::array<int, 3> AxesOf(RotationOrder order);

// Parses "XYZ", "zyx", ... (case-insensitive); nullopt for anything else.
std::optional<RotationOrder> ParseRotationOrder(std::string_view text);

// "XYZ" etc.
std::string_view ToString(RotationOrder order);

// The rotation for angles about X, Y and Z (radians), indexed by axis (not by application order),
// applied in `order`. The result is unit length.
Quat EulerToQuaternion(const Vec3& angles_xyz, RotationOrder order);

// The inverse of EulerToQuaternion: angles about X, Y and Z (radians, indexed by axis) with
// EulerToQuaternion(result, order) == q (as rotations). Of the infinitely many solutions (two
// families, each with 2*pi multiples per angle) it returns the one nearest `near` in the
// max-norm, so a sequence converted frame by frame, each near the previous, has no +-360 degree
// jumps and no flips between the two families except through gimbal lock. "Nearest" is the
// Euclidean distance between angle triples.
Vec3 QuaternionToEuler(const Quat& q, RotationOrder order, const Vec3& near = Vec3::Zero());

// The two solution families of q (angles by axis, each in (-pi, pi] or [-pi, 2pi) before
// wrapping): every Euler solution is one of these plus multiples of 2*pi per angle.
std::array<Vec3, 2> EulerSolutions(const Quat& q, RotationOrder order);

// The principal solution: the middle angle (the second applied) in [-pi/2, pi/2], the others in
// (-pi, pi]. What a first frame with nothing to follow is written as.
Vec3 QuaternionToEulerPrincipal(const Quat& q, RotationOrder order);

// The chooser behind the two above: the solution nearest `near` if given, else the principal one.
Vec3 ChooseEuler(const Quat& q, RotationOrder order, const Vec3* near);

// Rotations about two axes only: R = R_second(b) * R_first(a) (first applied first; the axes
// differ). TwoAxisRotation finds the (a, b), in radians, whose rotation is nearest q (largest
// |<q, q(a, b)>|, i.e. the smallest geodesic distance), in closed form: no Euler decomposition.
// For q already of that form it returns q's own angles (modulo 2*pi).
struct TwoAxisAngles {
    double first = 0.0;   // about axis `first_axis`, radians
    double second = 0.0;  // about axis `second_axis`, radians
};
TwoAxisAngles NearestTwoAxisAngles(const Quat& q, int first_axis, int second_axis);
Quat TwoAxisRotation(const TwoAxisAngles& angles, int first_axis, int second_axis);

// `angle` plus the multiple of 2*pi that brings it nearest `reference`.
double NearestEquivalentAngle(double angle, double reference);

}  // namespace mocap::math
