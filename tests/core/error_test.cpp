// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/error.h"

#include <gtest/gtest.h>

#include <utility>

#include "core/expected.h"

namespace mocap::core {
namespace {

TEST(Error, ToStringNamesFileLineAndColumn) {
    const Error located(ErrorKind::kInput, FileLoc{"a.asf", 12, 7}, "bad thing (expected X)");
    EXPECT_EQ(located.ToString(), "a.asf:12:7: bad thing (expected X)");
    const Error whole_file(ErrorKind::kInput, FileLoc{"a.amc", 0, 0}, "no frames");
    EXPECT_EQ(whole_file.ToString(), "a.amc: no frames");
    const Error plain(ErrorKind::kUsage, "bad flag");
    EXPECT_EQ(plain.ToString(), "bad flag");
    EXPECT_EQ(plain.kind(), ErrorKind::kUsage);
}

TEST(Expected, HoldsValueOrError) {
    Expected<int> ok = 3;
    ASSERT_TRUE(ok);
    EXPECT_EQ(*ok, 3);
    Expected<int> bad = Error(ErrorKind::kOutput, "disk full");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().message(), "disk full");
    Expected<void> done;
    EXPECT_TRUE(done);
    Expected<void> failed = Unexpected(Error(ErrorKind::kInput, "x"));
    EXPECT_FALSE(failed);
}

Expected<std::pair<int, int>> Halves(int n) {
    if (n % 2 != 0) return Error(ErrorKind::kUsage, "odd");
    return std::make_pair(n / 2, n / 2);
}

// Adds the halves of a and b; the first failure stops it. Counts the steps that ran.
Expected<int> SumOfHalves(int a, int b, int* steps) {
    MOCAP_ASSIGN_OR_RETURN(const auto& first, Halves(a));
    ++*steps;
    MOCAP_ASSIGN_OR_RETURN(auto second, Halves(b));
    ++*steps;
    int total = 0;
    MOCAP_ASSIGN_OR_RETURN(total, Expected<int>(first.first + second.first));
    MOCAP_TRY(total > 100 ? Expected<void>(Error(ErrorKind::kInput, "too big")) : Expected<void>());
    ++*steps;
    return total;
}

TEST(Expected, MacrosReturnTheFirstErrorAndUnwrapValues) {
    int steps = 0;
    EXPECT_EQ(*SumOfHalves(4, 6, &steps), 5);
    EXPECT_EQ(steps, 3);
    steps = 0;
    auto odd = SumOfHalves(4, 7, &steps);
    ASSERT_FALSE(odd);
    EXPECT_EQ(odd.error().message(), "odd");
    EXPECT_EQ(steps, 1);
    steps = 0;
    auto big = SumOfHalves(400, 2, &steps);
    ASSERT_FALSE(big);
    EXPECT_EQ(big.error().kind(), ErrorKind::kInput);
    EXPECT_EQ(steps, 2);
}

}  // namespace
}  // namespace mocap::core
