// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/amc_parser.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "acclaim/asf_parser.h"

namespace mocap::acclaim {
namespace {

// root (6 channels), a (rx ry rz), b (no dofs), c (rz). Layout: root 0..5, a 6..8, c 9.
constexpr const char* kAsf =
    ":units\n length 1\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n:bonedata\n"
    " begin\n  name a\n  direction 0 1 0\n  length 1\n  axis 0 0 0 XYZ\n  dof rx ry rz\n end\n"
    " begin\n  name b\n  direction 0 1 0\n  length 1\n  axis 0 0 0 XYZ\n end\n"
    " begin\n  name c\n  direction 0 1 0\n  length 1\n  axis 0 0 0 XYZ\n  dof rz\n end\n"
    ":hierarchy\n begin\n  root a\n  a b\n  b c\n end\n";

anim::RawSkeleton Skeleton() {
    auto r = ParseAsf(kAsf, "s.asf");
    EXPECT_TRUE(r) << r.error().ToString();
    return std::move(*r);
}

TEST(ParseAmc, ReadsFramesInDofOrder) {
    const char* text =
        "#!OML:ASF s.asf\n:FULLY-SPECIFIED\n:DEGREES\n"
        "1\nroot 1 2 3 4 5 6\na 7 8 9\nc 10\n"
        "2\r\nroot\t1.5e1 0 0 0 0 0\r\nc -1\r\n"  // CRLF, tabs, exponent, 'a' absent
        "3\nroot 0 0 0 0 0 0\na 0 0 0\nc 0\n";
    auto m = ParseAmc(text, "m.amc", Skeleton());
    ASSERT_TRUE(m) << m.error().ToString();
    EXPECT_EQ(m->num_frames, 3);
    EXPECT_EQ(m->first_frame_number, 1);
    EXPECT_TRUE(m->angles_in_degrees);
    ASSERT_EQ(m->layout.channels_per_frame, 10);
    const auto f0 = m->frame(0);
    for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(f0[i], i + 1);
    const auto f1 = m->frame(1);
    EXPECT_DOUBLE_EQ(f1[0], 15);
    EXPECT_DOUBLE_EQ(f1[6], 0);  // 'a' absent from frame 2: zero channels
    EXPECT_DOUBLE_EQ(f1[9], -1);
    EXPECT_TRUE(m->warnings.empty());
}

TEST(ParseAmc, RadiansKeywordAndDefaultFromSkeleton) {
    auto rad = ParseAmc(":RADIANS\n1\nroot 0 0 0 0 0 0\n", "m.amc", Skeleton());
    ASSERT_TRUE(rad);
    EXPECT_FALSE(rad->angles_in_degrees);
    auto dflt = ParseAmc("1\nroot 0 0 0 0 0 0\n", "m.amc", Skeleton());
    ASSERT_TRUE(dflt);
    EXPECT_TRUE(dflt->angles_in_degrees);  // the skeleton says deg
}

TEST(ParseAmc, ShortLastFrameIsAWarningNotAnError) {
    // The last frame lacks bone c, as when a file is cut at a line end (real CMU files are).
    auto m = ParseAmc("1\nroot 0 0 0 0 0 0\na 1 2 3\nc 4\n2\nroot 0 0 0 0 0 0\na 1 2 3\n", "m.amc",
                      Skeleton());
    ASSERT_TRUE(m) << m.error().ToString();
    EXPECT_EQ(m->num_frames, 2);
    ASSERT_EQ(m->warnings.size(), 1u);
    EXPECT_EQ(m->warnings[0].loc().line, 8);
    EXPECT_NE(m->warnings[0].message().find("bone 'c'"), std::string::npos);
}

TEST(ParseAmc, ACutInsideALineIsALocatedError) {
    // Cut at every byte that is not just after a line break (the last one: only the final line
    // break is missing): the file ends inside a line, located at the end of the text. Otherwise
    // "c 4.5" cut to "c 4." would read as a different number.
    const std::string text =
        ":DEGREES\n1\nroot 0 0 0 0 0 0\na 1 2 3\nc 4\n2\r\nroot 0 0 0 0 0 0\na 1 2 3\nc 4.5\n";
    for (std::size_t size = 1; size < text.size(); ++size) {
        if (text[size - 1] == '\n') continue;
        const std::string cut = text.substr(0, size);
        const std::size_t last_line =
            cut.rfind('\n') == std::string::npos ? 0 : cut.rfind('\n') + 1;
        const int line = 1 + static_cast<int>(std::count(cut.begin(), cut.end(), '\n'));
        auto m = ParseAmc(cut, "cut.amc", Skeleton());
        ASSERT_FALSE(m) << "cut at " << size << " was accepted";
        EXPECT_EQ(m.error().kind(), core::ErrorKind::kInput);
        EXPECT_EQ(m.error().ToString(),
                  fmt::format("cut.amc:{}:{}: the file ends inside a line (cut short? expected a "
                              "line break at the end of every line)",
                              line, size - last_line + 1))
            << "cut at " << size;
    }
}

TEST(ParseAmc, ACutAtALineEndKeepsItsMeaning) {
    const std::string frame1 = "1\nroot 0 0 0 0 0 0\na 1 2 3\nc 4\n";
    // After a whole frame: a shorter clip, nothing to report.
    auto whole = ParseAmc(frame1, "cut.amc", Skeleton());
    ASSERT_TRUE(whole) << whole.error().ToString();
    EXPECT_TRUE(whole->warnings.empty());
    // Inside the last frame: a warning, the missing bones keep zero channels.
    auto short_frame = ParseAmc(frame1 + "2\nroot 0 0 0 0 0 0\n", "cut.amc", Skeleton());
    ASSERT_TRUE(short_frame) << short_frame.error().ToString();
    ASSERT_EQ(short_frame->warnings.size(), 1u);
    EXPECT_EQ(short_frame->warnings[0].loc().line, 7);
    EXPECT_EQ(short_frame->warnings[0].loc().column, 1);
    // After a frame number: an error, as before.
    auto no_bones = ParseAmc(frame1 + "2\n", "cut.amc", Skeleton());
    ASSERT_FALSE(no_bones);
    EXPECT_NE(no_bones.error().message().find("no bone lines"), std::string::npos);
    // CRLF line ends are line ends.
    auto crlf = ParseAmc("1\r\nroot 0 0 0 0 0 0\r\n", "crlf.amc", Skeleton());
    ASSERT_TRUE(crlf) << crlf.error().ToString();
}

TEST(ParseAmc, AnUnterminatedLastLineIsAnErrorWhateverItHolds) {
    const std::string frame1 = "1\nroot 0 0 0 0 0 0\na 1 2 3\nc 4\n";
    const struct {
        std::string text;
        std::string loc;
    } cases[] = {
        {frame1 + "# the end", "m.amc:5:10"},  // a comment
        {frame1 + "  \t", "m.amc:5:4"},        // blanks
        {frame1 + "c 4\r", "m.amc:5:5"},       // CRLF cut before its LF
        {":FULLY-SPECIFIED", "m.amc:1:17"},    // a header-only file: cut, not "no frames"
    };
    for (const auto& c : cases) {
        auto m = ParseAmc(c.text, "m.amc", Skeleton());
        ASSERT_FALSE(m) << c.loc;
        EXPECT_EQ(m.error().ToString().substr(0, c.loc.size() + 2), c.loc + ": ");
        EXPECT_NE(m.error().message().find("the file ends inside a line"), std::string::npos);
    }
    // An error on an earlier line is reported first.
    auto earlier = ParseAmc("1\nzz 1\nroot 0 0 0 0 0 0", "m.amc", Skeleton());
    ASSERT_FALSE(earlier);
    EXPECT_EQ(earlier.error().loc().line, 2);
    EXPECT_NE(earlier.error().message().find("unknown bone 'zz'"), std::string::npos);
}

struct BadCase {
    std::string text;
    int line;
    int column;
    std::string fragment;
};

TEST(ParseAmc, RecordsTheLargestTranslationForTheScaleCheck) {
    // BuildClip refuses it once scaled (issue #18); the parser says where it is.
    auto r = ParseAmc("1\nroot 5 -7 0 1e300 0 0\na 1e300 2 3\n2\nroot -0 4.9e-324 0 0 0 0\n",
                      "m.amc", Skeleton());
    ASSERT_TRUE(r) << r.error().ToString();
    EXPECT_EQ(r->largest_length.size, 7);
    EXPECT_EQ(r->largest_length.what, "root ty");
    EXPECT_EQ(r->largest_length.loc.line, 2);
    EXPECT_EQ(r->largest_length.loc.column, 8);
}

TEST(ParseAmc, ErrorsNameLineColumnAndExpectation) {
    const std::string ok_frame = "root 0 0 0 0 0 0\na 1 2 3\nc 4\n";
    const BadCase cases[] = {
        {"1\nroot 0 0 0 0 0 0\nzz 1\n", 3, 1, "unknown bone 'zz'"},
        {"1\nroot 0 0 0 0 0 0\na 1 2\n", 3, 6, "bone 'a' has 2 values, expected 3 (rx ry rz)"},
        {"1\nroot 0 0 0 0 0 0\na 1 2 3 4\n", 3, 9, "more than 3 values"},
        {"1\nroot 0 0 0 0 0 0\na 1 x 3\n", 3, 5, "expected a number for a ry, found 'x'"},
        {"1\nroot 0 0 0 0 0 0\na 1 nan 3\n", 3, 5, "expected a finite number"},
        {"1\nroot 0 0 0 0 0 0\na 1 -inf 3\n", 3, 5, "expected a finite number"},
        {"1\nroot 0 0 0 0 0 0\na 1 1e400 3\n", 3, 5, "'1e400', out of range"},
        {"1\nroot 0 NaN 0 0 0 0\n", 2, 8, "root ty is 'NaN' (expected a finite number)"},
        {"1\nroot 0 0 0 0 0 infinity\n", 2, 16, "expected a finite number"},
        {"1\nroot 0 0 0 0 0 0\nroot 0 0 0 0 0 0\n", 3, 1, "appears twice in frame 1"},
        {"1\n" + ok_frame + "3\n" + ok_frame, 5, 1, "frame number 3 out of sequence (expected 2)"},
        {"root 0 0 0 0 0 0\n", 1, 1, "before the first frame number"},
        {"1 2\n" + ok_frame, 1, 3, "after frame number 1"},
        {"1\n" + ok_frame + "2\n", 6, 1, "no bone lines"},
        {"1\n" + ok_frame + ":DEGREES\n", 5, 1, "header keyword ':DEGREES' after the first frame"},
        {"1\n( 0\n", 2, 1, "expected a frame number or a bone line"},
    };
    for (const BadCase& c : cases) {
        auto r = ParseAmc(c.text, "bad.amc", Skeleton());
        ASSERT_FALSE(r) << "expected an error containing: " << c.fragment;
        const core::Error& e = r.error();
        EXPECT_EQ(e.kind(), core::ErrorKind::kInput);
        EXPECT_EQ(e.loc().line, c.line) << e.ToString();
        EXPECT_EQ(e.loc().column, c.column) << e.ToString();
        EXPECT_NE(e.message().find(c.fragment), std::string::npos) << e.ToString();
    }
    auto empty = ParseAmc("# only a comment\n:FULLY-SPECIFIED\n", "e.amc", Skeleton());
    ASSERT_FALSE(empty);
    EXPECT_EQ(empty.error().ToString(),
              "e.amc: no frames (expected a frame number line followed by bone lines)");
}

}  // namespace
}  // namespace mocap::acclaim
