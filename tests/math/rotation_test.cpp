// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "math/rotation.h"

#include <gtest/gtest.h>

#include <random>

#include "test_support.h"

namespace mocap::math {
namespace {

constexpr RotationOrder kAllOrders[] = {RotationOrder::kXYZ, RotationOrder::kXZY,
                                        RotationOrder::kYXZ, RotationOrder::kYZX,
                                        RotationOrder::kZXY, RotationOrder::kZYX};

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }

TEST(RotationOrder, Parse) {
    EXPECT_EQ(ParseRotationOrder("XYZ"), RotationOrder::kXYZ);
    EXPECT_EQ(ParseRotationOrder("zyx"), RotationOrder::kZYX);
    EXPECT_EQ(ParseRotationOrder("yZx"), RotationOrder::kYZX);
    EXPECT_FALSE(ParseRotationOrder("XYX"));
    EXPECT_FALSE(ParseRotationOrder("XY"));
    EXPECT_FALSE(ParseRotationOrder(""));
    for (RotationOrder o : kAllOrders) {
        EXPECT_EQ(ParseRotationOrder(ToString(o)), o);
    }
}

// Order XYZ means x is applied first: R = Rz(z) Ry(y) Rx(x) for column vectors.
TEST(EulerToQuaternion, XyzAppliesXFirst) {
    const Vec3 a(DegToRad(30), DegToRad(45), DegToRad(60));
    const Eigen::Matrix3d expected = Rz(a.z()) * Ry(a.y()) * Rx(a.x());
    const Eigen::Matrix3d got = EulerToQuaternion(a, RotationOrder::kXYZ).toRotationMatrix();
    EXPECT_LT((got - expected).norm(), 1e-12);
}

TEST(EulerToQuaternion, EveryOrderMatchesItsMatrixProduct) {
    const Vec3 a(0.3, -1.1, 2.0);
    const Eigen::Matrix3d R[3] = {Rx(a.x()), Ry(a.y()), Rz(a.z())};
    for (RotationOrder o : kAllOrders) {
        const auto axes = AxesOf(o);
        const Eigen::Matrix3d expected = R[axes[2]] * R[axes[1]] * R[axes[0]];
        EXPECT_LT((EulerToQuaternion(a, o).toRotationMatrix() - expected).norm(), 1e-12)
            << ToString(o);
    }
}

// A non-symmetric case: XYZ and ZYX differ, and a known vector lands where worked out by hand.
TEST(EulerToQuaternion, OrderMattersOnAKnownVector) {
    const Vec3 a(DegToRad(90), DegToRad(90), 0);
    // XYZ: Rx(90) takes +y to +z, then Ry(90) takes +z to +x.
    EXPECT_TRUE(testing::VecNear(EulerToQuaternion(a, RotationOrder::kXYZ) * Vec3::UnitY(),
                                 Vec3::UnitX(), 1e-12));
    // ZYX (y then x): Ry(90) leaves +y, then Rx(90) takes +y to +z.
    EXPECT_TRUE(testing::VecNear(EulerToQuaternion(a, RotationOrder::kZYX) * Vec3::UnitY(),
                                 Vec3::UnitZ(), 1e-12));
}

// Random rotations in every order convert back to angles that rebuild the same rotation; both
// solution families are exercised by asking for the one nearest angles of the other family.
TEST(QuaternionToEuler, RoundTripsEveryOrder) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (RotationOrder o : kAllOrders) {
        const auto axes = AxesOf(o);
        for (int i = 0; i < 200; ++i) {
            const Vec3 a(angle(rng), angle(rng), angle(rng));
            const Quat q = EulerToQuaternion(a, o);
            const Vec3 back = QuaternionToEuler(q, o, a);
            EXPECT_TRUE(testing::QuatNear(EulerToQuaternion(back, o), q, 1e-9)) << ToString(o);
            // Nearest `a` itself: the same angles come back.
            EXPECT_TRUE(testing::VecNear(back, a, 1e-7)) << ToString(o);
            Vec3 other = a;
            other[axes[2]] += kPi;
            other[axes[1]] = kPi - a[axes[1]];
            other[axes[0]] += kPi;
            EXPECT_TRUE(testing::VecNear(QuaternionToEuler(q, o, other), other, 1e-7))
                << ToString(o);
        }
    }
}

// Angles near the previous frame's: crossing 180 degrees continues to 181, not -179.
TEST(QuaternionToEuler, ChoosesTheSolutionNearestThePreviousFrame) {
    const Vec3 prev(0, 0, DegToRad(179));
    const Quat q = EulerToQuaternion(Vec3(0, 0, DegToRad(181)), RotationOrder::kXYZ);
    EXPECT_TRUE(testing::VecNear(QuaternionToEuler(q, RotationOrder::kXYZ, prev),
                                 Vec3(0, 0, DegToRad(181)), 1e-9));
    EXPECT_NEAR(NearestEquivalentAngle(DegToRad(-179), DegToRad(179)), DegToRad(181), 1e-12);
    EXPECT_NEAR(NearestEquivalentAngle(DegToRad(725), 0), DegToRad(5), 1e-12);
}

// The principal solution keeps the middle angle within +-90 degrees.
TEST(QuaternionToEulerPrincipal, MiddleAngleWithinNinetyDegrees) {
    const Vec3 a(0, DegToRad(120), DegToRad(30));
    const Quat q = EulerToQuaternion(a, RotationOrder::kXYZ);
    const Vec3 principal = QuaternionToEulerPrincipal(q, RotationOrder::kXYZ);
    EXPECT_LE(std::abs(principal.y()), kPi / 2 + 1e-12);
    EXPECT_NEAR(std::abs(principal.x()), kPi, 1e-9);  // the other family: (180, 60, -150)
    EXPECT_TRUE(testing::QuatNear(EulerToQuaternion(principal, RotationOrder::kXYZ), q, 1e-12));
}

// Every pair of axes: a rotation of the two-axis form comes back with its own angles, and for a
// perturbed rotation the closed form beats (or ties) a fine search over the angles.
TEST(NearestTwoAxisAngles, RecoversAnglesAndIsNearest) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::normal_distribution<double> noise(0.0, 0.02);
    for (int first = 0; first < 3; ++first) {
        for (int second = 0; second < 3; ++second) {
            if (first == second) continue;
            for (int i = 0; i < 100; ++i) {
                const double a = angle(rng), b = angle(rng);
                Vec3 euler = Vec3::Zero();
                euler[first] = a;
                euler[second] = b;
                // Build with the matrix path: R = R_second(b) R_first(a).
                const Quat q = Quat(Eigen::AngleAxisd(b, Vec3::Unit(second))) *
                               Quat(Eigen::AngleAxisd(a, Vec3::Unit(first)));
                const TwoAxisAngles got = NearestTwoAxisAngles(q, first, second);
                EXPECT_TRUE(testing::QuatNear(TwoAxisRotation(got, first, second), q, 1e-12));
                EXPECT_NEAR(NearestEquivalentAngle(got.first, a), a, 1e-9);
                EXPECT_NEAR(NearestEquivalentAngle(got.second, b), b, 1e-9);
                // Off the two-axis set: no nearby angle pair does better.
                const Quat off =
                    (q * Quat(Eigen::AngleAxisd(noise(rng),
                                                Vec3(noise(rng), noise(rng), 1).normalized())))
                        .normalized();
                const TwoAxisAngles p = NearestTwoAxisAngles(off, first, second);
                const double best = std::abs(TwoAxisRotation(p, first, second).dot(off));
                for (double da : {-1e-3, 0.0, 1e-3}) {
                    for (double db : {-1e-3, 0.0, 1e-3}) {
                        const double d = std::abs(
                            TwoAxisRotation({p.first + da, p.second + db}, first, second).dot(off));
                        EXPECT_LE(d, best + 1e-15);
                    }
                }
            }
        }
    }
}

}  // namespace
}  // namespace mocap::math
