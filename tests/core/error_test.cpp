// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/error.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace mocap::core
