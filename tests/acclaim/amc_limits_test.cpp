// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The AMC parser's limits and hostile-input errors (issue #7): memory is bounded by the limits,
// whatever a file claims, and each refusal is located.
#include <gtest/gtest.h>

#include <string>

#include "acclaim/amc_parser.h"
#include "acclaim/asf_parser.h"
#include "acclaim/tokenizer.h"
#include "anim/skeleton.h"

namespace mocap::acclaim {
namespace {

// root (6 channels) and a (rx).
constexpr const char* kAsf =
    ":units\n length 1\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n:bonedata\n"
    " begin\n  name a\n  direction 0 1 0\n  length 1\n  axis 0 0 0 XYZ\n  dof rx\n end\n"
    ":hierarchy\n begin\n  root a\n end\n";

anim::RawSkeleton Skeleton(const char* text = kAsf) {
    auto r = ParseAsf(text, "s.asf");
    EXPECT_TRUE(r) << r.error().ToString();
    return std::move(*r);
}

std::string ErrorOf(const std::string& amc, const anim::RawSkeleton& skeleton) {
    auto m = ParseAmc(amc, "m.amc", skeleton);
    return m ? std::string("(parsed)") : m.error().ToString();
}

TEST(AmcLimits, AFrameNumberWithNoBoneLinesIsAnError) {
    EXPECT_EQ(ErrorOf("1\nroot 0 0 0 0 0 0\n2\n3\nroot 0 0 0 0 0 0\n", Skeleton()),
              "m.amc:4:1: frame 2 has no bone lines (expected bone lines after each frame "
              "number)");
}

TEST(AmcLimits, AFrameNumberTooLargeForAnIntegerIsOutOfRange) {
    EXPECT_EQ(ErrorOf("99999999999999999999\nroot 0 0 0 0 0 0\n", Skeleton()),
              "m.amc:1:1: frame number '99999999999999999999' is out of range (expected 0 to "
              "1000000000)");
}

TEST(AmcLimits, AValueTooLargeForADoubleIsOutOfRange) {
    EXPECT_EQ(ErrorOf("1\nroot 0 0 0 0 0 0\na 1e400\n", Skeleton()),
              "m.amc:3:3: a rx is '1e400', out of range (expected a finite number)");
}

TEST(AmcLimits, BoneFramesAreBounded) {
    // 1024 bones without dofs: each frame costs 1025 rotations in the clip, so the bone-frame
    // bound stops the file long before 4.32 M frames.
    std::string asf = ":units\n length 1\n:root\n order TX TY TZ RX RY RZ\n:bonedata\n";
    std::string hierarchy = ":hierarchy\n begin\n";
    for (int i = 0; i < 1024; ++i) {
        asf += " begin\n  name b" + std::to_string(i) + "\n  direction 0 1 0\n  length 1\n end\n";
        hierarchy += "  root b" + std::to_string(i) + "\n";
    }
    const auto skeleton = Skeleton((asf + hierarchy + " end\n").c_str());
    const long long limit = kMaxAmcBoneFrames / 1025;
    std::string amc;
    for (long long f = 1; f <= limit + 1; ++f) amc += std::to_string(f) + "\nroot 0 0 0 0 0 0\n";
    const std::string error = ErrorOf(amc, skeleton);
    EXPECT_NE(error.find(std::to_string(limit + 1) + ": the motion is too large"),
              std::string::npos)
        << error;
    EXPECT_EQ(error.rfind("m.amc:" + std::to_string(2 * limit + 1) + ":1: ", 0), 0u) << error;
}

TEST(Tokenizer, TellsOutOfRangeNumbersFromNonNumbers) {
    EXPECT_TRUE(IsOutOfRangeNumber("1e400"));
    EXPECT_TRUE(IsOutOfRangeNumber("-1e999"));
    EXPECT_FALSE(IsOutOfRangeNumber("1e300"));
    EXPECT_FALSE(IsOutOfRangeNumber("abc"));
    EXPECT_FALSE(IsOutOfRangeNumber("1e400x"));
    EXPECT_TRUE(IsOutOfRangeNumber("99999999999999999999", /*integer=*/true));
    EXPECT_FALSE(IsOutOfRangeNumber("9999", /*integer=*/true));
}

TEST(AsfLimits, ABoneOverAThousandKilometresIsAnError) {
    const std::string asf =
        ":units\n length 1\n:root\n order TX TY TZ RX RY RZ\n:bonedata\n begin\n  name a\n"
        "  direction 0 1 0\n  length 1e300\n end\n:hierarchy\n begin\n  root a\n end\n";
    auto raw = ParseAsf(asf, "s.asf");
    ASSERT_TRUE(raw) << raw.error().ToString();
    auto skeleton = anim::BuildSkeleton(*raw, raw->DefaultScale());
    ASSERT_FALSE(skeleton);
    EXPECT_EQ(skeleton.error().ToString().rfind("s.asf:6:2: bone 'a' is 2.54e+298 m long", 0), 0u)
        << skeleton.error().ToString();
}

}  // namespace
}  // namespace mocap::acclaim
