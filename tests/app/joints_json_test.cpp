// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `joints --format json` through the real binary, read back with nlohmann::json: the output is
// valid JSON, with the same data as the CSV, even when paths and bone names hold quotes,
// backslashes, newlines, control bytes or bytes that are not UTF-8.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace mocap::app {
namespace {

namespace fs = std::filesystem;

using ::mocap::testing::RunCli;
using ::mocap::testing::RunResult;
using ::mocap::testing::Slurp;
using Json = nlohmann::json;

// `text` as one word for /bin/sh: in single quotes, each ' written as '\''. Newlines, double
// quotes and backslashes need nothing inside single quotes.
std::string ShellQuote(const std::string& text) {
    std::string out = "'";
    for (const char c : text) {
        if (c == '\'') {
            out += "'\\''";
        } else {
            out += c;
        }
    }
    return out + "'";
}

// `text` with every whole word `from` (bounded by whitespace or the text's ends) replaced by `to`.
std::string ReplaceWord(const std::string& text, const std::string& from, const std::string& to) {
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    std::string out;
    std::size_t pos = 0;
    for (std::size_t hit; (hit = text.find(from, pos)) != std::string::npos;
         pos = hit + from.size()) {
        out.append(text, pos, hit - pos);
        const bool starts = hit == 0 || is_space(text[hit - 1]);
        const std::size_t end = hit + from.size();
        const bool ends = end == text.size() || is_space(text[end]);
        out += starts && ends ? to : from;
    }
    out.append(text, pos, std::string::npos);
    return out;
}

// The demo skeleton and throw copied into `dir` (created; any name) as `asf_name` and `amc_name`,
// with the bone `lthumb` renamed to `bone` in both files.
void CopyDemoClip(const fs::path& dir, const std::string& asf_name, const std::string& amc_name,
                  const std::string& bone) {
    fs::create_directories(dir);
    const std::string data = testing::DataDir();
    std::ofstream(dir / asf_name, std::ios::binary)
        << ReplaceWord(Slurp(data + "/skeleton.asf"), "lthumb", bone);
    std::ofstream(dir / amc_name, std::ios::binary)
        << ReplaceWord(Slurp(data + "/throw.amc"), "lthumb", bone);
}

// Parses `text` as one JSON document, failing the test (with the parser's message) if it is not.
Json ParseOrFail(const std::string& text) {
    try {
        return Json::parse(text);
    } catch (const Json::parse_error& e) {
        ADD_FAILURE() << "not valid JSON: " << e.what() << "\n" << text.substr(0, 2000);
        return Json();
    }
}

struct CsvRow {
    int frame = -1;
    std::string bone;
    std::array<double, 3> p{};
};

// The rows of `joints` CSV output (header skipped). The bone is everything between the first
// comma and the last three, so names with odd bytes parse too.
std::vector<CsvRow> ParseCsv(const std::string& text) {
    std::vector<CsvRow> rows;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);  // frame,bone,x,y,z
    while (std::getline(in, line)) {
        std::size_t c[4];
        c[0] = line.find(',');
        c[3] = line.rfind(',');
        c[2] = line.rfind(',', c[3] - 1);
        c[1] = line.rfind(',', c[2] - 1);
        CsvRow row;
        row.frame = std::stoi(line.substr(0, c[0]));
        row.bone = line.substr(c[0] + 1, c[1] - c[0] - 1);
        for (int k = 0; k < 3; ++k) row.p[k] = std::stod(line.substr(c[k + 1] + 1));
        rows.push_back(row);
    }
    return rows;
}

// A folder and file names holding a newline, double and single quotes and a backslash, and a bone
// name holding a double quote, a backslash and control bytes: the JSON parses, every string
// reads back byte for byte, and the numbers equal the CSV's.
TEST(JointsJson, HostilePathsAndBoneNamesYieldValidJson) {
    const std::string scratch = testing::ScratchDir("joints_json_hostile");
    const std::string sub = "take \"1\"\nit's\\here";
    const std::string bone = std::string("l\"th\\umb\x01\x1f");
    const std::string asf = sub + "/skel\n\"eton\".asf";
    const std::string amc = sub + "/thr\"ow\n.amc";
    CopyDemoClip(fs::path(scratch) / sub, "skel\n\"eton\".asf", "thr\"ow\n.amc", bone);

    const std::string clip = ShellQuote(asf) + " " + ShellQuote(amc) + " --frames 219:223";
    const RunResult r = RunCli("joints " + clip + " --format json --ball --release 221f -q -o " +
                                   ShellQuote(sub + "/out\n\".json"),
                               scratch);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string text = Slurp(scratch + "/" + sub + "/out\n\".json");
    const Json doc = ParseOrFail(text);
    ASSERT_TRUE(doc.is_object()) << text;

    EXPECT_EQ(doc.at("skeleton"), asf);
    EXPECT_EQ(doc.at("motion"), amc);
    EXPECT_EQ(doc.at("units"), "m");
    EXPECT_EQ(doc.at("source_fps"), 120.0);
    EXPECT_EQ(doc.at("fps"), 120.0);
    EXPECT_EQ(doc.at("warp"), "none");
    const Json& bones = doc.at("bones");
    ASSERT_EQ(bones.size(), 32u);  // 31 bones and the ball
    EXPECT_EQ(bones.front(), "root");
    EXPECT_EQ(bones.back(), "ball");
    int hostile = 0;
    for (const Json& b : bones) hostile += b == bone;
    EXPECT_EQ(hostile, 1) << bones.dump();

    // The same numbers as the CSV: both are rounded to 6 decimals, so they read back as the
    // same doubles.
    const RunResult csv_run = RunCli("joints " + clip + " --ball --release 221f -q", scratch);
    ASSERT_EQ(csv_run.exit_code, 0) << csv_run.err;
    const std::vector<CsvRow> csv = ParseCsv(csv_run.out);
    const Json& frames = doc.at("frames");
    ASSERT_EQ(frames.size(), 4u);
    ASSERT_EQ(csv.size(), 4u * bones.size());
    std::size_t row = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const Json& frame = frames[f];
        EXPECT_EQ(frame.at("frame"), 219 + static_cast<int>(f));
        EXPECT_DOUBLE_EQ(frame.at("time").get<double>(), (219 + f) / 120.0);
        EXPECT_DOUBLE_EQ(frame.at("source_time").get<double>(), (219 + f) / 120.0);
        const Json& positions = frame.at("positions");
        ASSERT_EQ(positions.size(), bones.size());
        for (std::size_t i = 0; i < positions.size(); ++i, ++row) {
            EXPECT_EQ(csv[row].frame, 219 + static_cast<int>(f));
            EXPECT_EQ(csv[row].bone, bones[i].get<std::string>());
            ASSERT_EQ(positions[i].size(), 3u);
            for (int k = 0; k < 3; ++k) {
                EXPECT_EQ(positions[i][k].get<double>(), csv[row].p[k])
                    << "frame " << 219 + f << " " << csv[row].bone << " axis " << k;
            }
        }
    }
}

// Bytes that are not UTF-8 in a path or a bone name (an ASF is bytes) still give valid JSON:
// each such byte becomes U+FFFD.
TEST(JointsJson, BytesThatAreNotUtf8BecomeReplacementCharacters) {
    const std::string scratch = testing::ScratchDir("joints_json_not_utf8");
    CopyDemoClip(scratch, "sk\xff.asf", "th\xc3.amc", "lth\xfe\xffumb");
    const RunResult r = RunCli("joints " + ShellQuote("sk\xff.asf") + " " +
                                   ShellQuote("th\xc3.amc") + " --format json --frames 0:2",
                               scratch);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const Json doc = ParseOrFail(r.out);
    ASSERT_TRUE(doc.is_object()) << r.out;
    const std::string replacement = "\xef\xbf\xbd";  // U+FFFD in UTF-8
    EXPECT_EQ(doc.at("skeleton"), "sk" + replacement + ".asf");
    EXPECT_EQ(doc.at("motion"), "th" + replacement + ".amc");
    int replaced = 0;
    for (const Json& b : doc.at("bones"))
        replaced += b == "lth" + replacement + replacement + "umb";
    EXPECT_EQ(replaced, 1) << doc.at("bones").dump();
    EXPECT_EQ(doc.at("frames").size(), 2u);
}

// The tiny clip's document, value by value, and --precision: values are rounded to that many
// decimals (and never print as -0).
TEST(JointsJson, CarriesTheRatesTimesAndRoundedPositions) {
    const std::string dir = testing::ScratchDir("joints_json_tiny");
    std::ofstream(dir + "/tiny.asf")
        << ":units\n length 1\n angle deg\n:root\n order TX TY TZ RX RY RZ\n axis XYZ\n"
           ":bonedata\n begin\n  name a\n  direction 0 1 0\n  length 2\n  axis 0 0 0 XYZ\n"
           "  dof rx\n end\n begin\n  name b\n  direction 1 0 0\n  length 1\n  axis 0 0 0 XYZ\n"
           " end\n:hierarchy\n begin\n  root a\n  a b\n end\n";
    std::ofstream(dir + "/tiny.amc") << ":FULLY-SPECIFIED\n:DEGREES\n1\nroot 0 0 0 0 0 0\na 0\n"
                                        "2\nroot 1 0 0 0 0 0\na 90\n3\nroot -0.0000001 0 0 0 0 0\n"
                                        "a 0\n";
    RunResult r = RunCli("joints tiny.asf tiny.amc --scale 1 --format json", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    Json doc = ParseOrFail(r.out);
    EXPECT_EQ(doc.at("bones"), Json({"root", "a", "b"}));
    EXPECT_EQ(doc.at("scale"), 1.0);
    ASSERT_EQ(doc.at("frames").size(), 3u);
    const Json& f1 = doc.at("frames")[1];
    EXPECT_EQ(f1.at("frame"), 1);
    EXPECT_DOUBLE_EQ(f1.at("time").get<double>(), 1 / 120.0);
    EXPECT_DOUBLE_EQ(f1.at("source_time").get<double>(), 1 / 120.0);
    // Frame 1: root moved to x=1; a turned 90 degrees about x, so it points along +z.
    EXPECT_EQ(f1.at("positions"), Json({{1.0, 0.0, 0.0}, {1.0, 0.0, 2.0}, {2.0, 0.0, 2.0}}));
    // Frame 2: the root at x = -1e-7 rounds to 0 at 6 decimals, printed as 0, not -0.
    EXPECT_EQ(r.out.find("-0.0,"), std::string::npos) << r.out;
    EXPECT_EQ(doc.at("frames")[2].at("positions")[0], Json({0.0, 0.0, 0.0}));

    // At 240 fps, frame 1 is halfway between source frames 0 and 1: a at 45 degrees, so its end
    // is at 2 sin 45 = 1.41421356...; with --precision 3 it prints as 1.414.
    r = RunCli("joints tiny.asf tiny.amc --scale 1 --fps 240 --precision 3 --format json", dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    doc = ParseOrFail(r.out);
    EXPECT_EQ(doc.at("fps"), 240.0);
    EXPECT_EQ(doc.at("frames").size(), 5u);
    EXPECT_EQ(doc.at("frames")[1].at("positions")[1], Json({0.5, 1.414, 1.414}));
    EXPECT_NE(r.out.find("[0.5,1.414,1.414]"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace mocap::app
