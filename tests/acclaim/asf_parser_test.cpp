// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/asf_parser.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mocap::acclaim {
namespace {

using anim::Channel;
using anim::RawBone;

// A small, complete ASF exercising every section. Line numbers matter to the tests below.
constexpr const char* kAsf = R"(# comment line
:version 1.10
:name test
:units
  mass 1.0
  length 0.45
  angle deg
:documentation
   free text: not parsed
:root
   order TX TY TZ RX RY RZ
   axis XYZ
   position 0 0 0
   orientation 0 0 0
:bonedata
  begin
     id 1
     name hip
     direction 0 -1 0
     length 10
     axis 0 0 20  XYZ
    dof rx ry rz
    limits (-160.0 20.0)
           (-70.0 70.0)
           (-inf inf)
  end
  begin
     id 2
     name knee
     direction 0 -1 0
     length 8
     axis 0 0 0 ZYX
    dof rx
    limits (-10.0 170.0)
  end
:hierarchy
  begin
    root hip
    hip knee
  end
)";

TEST(ParseAsf, ReadsEverySection) {
    auto r = ParseAsf(kAsf, "t.asf");
    ASSERT_TRUE(r) << r.error().ToString();
    EXPECT_EQ(r->version, "1.10");
    EXPECT_EQ(r->name, "test");
    EXPECT_DOUBLE_EQ(r->length_unit, 0.45);
    EXPECT_TRUE(r->angles_in_degrees);
    ASSERT_EQ(r->root_order.size(), 6u);
    EXPECT_EQ(r->root_order[0], Channel::kTx);
    EXPECT_EQ(r->root_order[5], Channel::kRz);
    ASSERT_EQ(r->bones.size(), 2u);
    const RawBone& hip = r->bones[0];
    EXPECT_EQ(hip.name, "hip");
    EXPECT_EQ(hip.id, 1);
    EXPECT_DOUBLE_EQ(hip.length, 10);
    EXPECT_DOUBLE_EQ(hip.axis.z(), 20);
    ASSERT_EQ(hip.dofs.size(), 3u);
    ASSERT_EQ(hip.limits.size(), 3u);
    EXPECT_DOUBLE_EQ(hip.limits[1].lo, -70);
    EXPECT_TRUE(std::isinf(hip.limits[2].lo) && hip.limits[2].lo < 0);
    EXPECT_EQ(hip.parent, RawBone::kRootParent);
    EXPECT_EQ(r->bones[1].parent, 0);
    EXPECT_EQ(r->bones[1].axis_order, math::RotationOrder::kZYX);
    EXPECT_EQ(hip.decl_loc.line, 16);
}

TEST(ParseAsf, ToleratesCrlfTabsTrailingSpacesAndKeywordCase) {
    std::string text = kAsf;
    std::string crlf;
    for (char c : text) {
        if (c == '\n')
            crlf += "  \t\r\n";  // trailing blanks and CRLF on every line
        else
            crlf += c;
    }
    for (const char* kw : {":units", ":root", ":bonedata", ":hierarchy", "begin", "direction"}) {
        std::string upper = kw;
        for (char& c : upper) c = static_cast<char>(std::toupper(c));
        for (std::size_t pos = 0; (pos = crlf.find(kw, pos)) != std::string::npos;) {
            crlf.replace(pos, upper.size(), upper);
            pos += upper.size();
        }
    }
    auto r = ParseAsf(crlf, "t.asf");
    ASSERT_TRUE(r) << r.error().ToString();
    EXPECT_EQ(r->bones.size(), 2u);
    EXPECT_EQ(r->bones[0].limits.size(), 3u);
}

TEST(ParseAsf, AcceptsTranslationAndLengthDofsAndRadians) {
    const char* text =
        ":units\n angle rad\n:root\n order TX TY TZ RZ RY RX\n axis ZYX\n:bonedata\n begin\n"
        "  name a\n  direction 1 0 0\n  length 2\n  axis 0 0 0 XYZ\n  dof tx ty tz l rz\n"
        " end\n:hierarchy\n begin\n  root a\n end\n";
    auto r = ParseAsf(text, "t.asf");
    ASSERT_TRUE(r) << r.error().ToString();
    EXPECT_FALSE(r->angles_in_degrees);
    EXPECT_EQ(r->root_axis_order, math::RotationOrder::kZYX);
    EXPECT_EQ(r->root_order[3], Channel::kRz);
    ASSERT_EQ(r->bones[0].dofs.size(), 5u);
    EXPECT_EQ(r->bones[0].dofs[3], Channel::kL);
}

// Replaces the first occurrence of `from` in kAsf.
std::string Edit(const std::string& from, const std::string& to) {
    std::string text = kAsf;
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return text.replace(pos, from.size(), to);
}

struct BadCase {
    std::string text;
    int line;
    int column;
    std::string fragment;
};

// Every malformed input gives one located error; each case pins line, column and a fragment.
TEST(ParseAsf, ErrorsNameLineColumnAndExpectation) {
    const BadCase cases[] = {
        {Edit("length 10", "length ten"), 20, 13, "expected a number for the bone length"},
        {Edit("length 10", "length nan"), 20, 13, "expected a finite number"},
        {Edit("length 10", "length -3"), 20, 13, "negative"},
        {Edit("length 10", "length 10 11"), 20, 16, "expected end of line"},
        {Edit("direction 0 -1 0\n     length 10", "direction 0 -1 inf\n     length 10"), 19, 21,
         "expected a finite number"},
        {Edit("  XYZ\n    dof rx ry rz", "  XYQ\n    dof rx ry rz"), 21, 19, "rotation order"},
        {Edit("dof rx ry rz", "dof rx ry rw"), 22, 15, "unknown dof 'rw'"},
        {Edit("dof rx ry rz", "dof rx ry rx"), 22, 15, "listed twice"},
        {Edit("           (-inf inf)\n", ""), 25, 3, "expected '(' to start limit 3 of 3"},
        {Edit("(-70.0 70.0)", "(-70.0 70.0"), 24, 23, "expected ')'"},
        {Edit("id 1", "idx 1"), 17, 6, "expected id, name, direction"},
        {Edit("name knee", "name hip"), 29, 11, "duplicate bone 'hip'"},
        {Edit("name knee", "name root"), 29, 11, "cannot be named 'root'"},
        {Edit("hip knee", "hip kneee"), 39, 9, "unknown bone 'kneee'"},
        {Edit("hip knee", "hipp knee"), 39, 5, "unknown bone 'hipp'"},
        {Edit("root hip\n    hip knee", "root hip\n    hip knee\n    knee hip"), 40, 10,
         "already has a parent"},
        {Edit("root hip\n    hip knee", "knee hip\n    hip knee"), 38, 10,
         "not connected to the root"},
        {Edit("angle deg", "angle grad"), 7, 9, "unknown angle unit 'grad'"},
        {Edit("length 0.45", "length 0"), 6, 3, "must be > 0"},
        // Issue #18: a length unit whose scale (0.0254 / L) is not a scale BuildSkeleton takes.
        {Edit("length 0.45", "length 1e-320"), 6, 3, "length unit 1e-320 is out of range"},
        {Edit("length 0.45", "length 1e300"), 6, 3, "a scale of 1e-09 to 1e+09 metres"},
        {Edit("length 0.45", "length -0"), 6, 3, "must be > 0"},
        {Edit("length 10", "length 1e400"), 20, 13, "'1e400', out of range"},
        {Edit("direction 0 -1 0\n     length 10", "direction 0 nan 0\n     length 10"), 19, 18,
         "expected a finite number"},
        {Edit("axis 0 0 20", "axis 0 -inf 20"), 21, 13, "expected a finite number"},
        {Edit("order TX TY TZ RX RY RZ", "order TX TY TZ RX RY RQ"), 11, 25,
         "unknown root channel"},
        {Edit("  end\n:hierarchy", ":hierarchy"), 35, 1, "inside the bone block begun at line 27"},
        {std::string(kAsf).substr(0, std::string(kAsf).find("  end\n  begin")), 26, 1,
         "file ends inside the bone block begun at line 16"},
        {std::string(kAsf).substr(0, std::string(kAsf).rfind("  end")), 40, 1,
         "file ends inside :hierarchy begun at line 36"},
        {"garbage\x01\n", 1, 1, "expected a section keyword"},
    };
    for (const BadCase& c : cases) {
        auto r = ParseAsf(c.text, "bad.asf");
        ASSERT_FALSE(r) << "expected an error containing: " << c.fragment;
        const core::Error& e = r.error();
        EXPECT_EQ(e.kind(), core::ErrorKind::kInput);
        EXPECT_EQ(e.loc().file, "bad.asf");
        EXPECT_EQ(e.loc().line, c.line) << e.ToString();
        EXPECT_EQ(e.loc().column, c.column) << e.ToString();
        EXPECT_NE(e.message().find(c.fragment), std::string::npos) << e.ToString();
    }
}

TEST(ParseAsf, WholeFileErrors) {
    {
        auto r = ParseAsf("", "empty.asf");
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().ToString(),
                  "empty.asf: no :bonedata section (expected an ASF skeleton file)");
    }
    {
        // A bone no hierarchy line mentions.
        auto r = ParseAsf(Edit("    hip knee\n", ""), "t.asf");
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().loc().line, 27);  // the knee's block
        EXPECT_NE(r.error().message().find("has no parent"), std::string::npos);
    }
}

}  // namespace
}  // namespace mocap::acclaim
