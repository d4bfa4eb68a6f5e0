// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/tokenizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mocap::acclaim {
namespace {

TEST(Tokenizer, TracksLinesAndColumnsThroughCrlfTabsAndComments) {
    Tokenizer tok("# header\r\n  :units\t x\r\nlimits (-1.5 inf)# tail\n", "t.asf");
    Token t = tok.Next();
    EXPECT_EQ(t.kind, Token::Kind::kNewline);  // the comment line's end
    t = tok.Next();
    EXPECT_EQ(t.text, ":units");
    EXPECT_EQ(t.line, 2);
    EXPECT_EQ(t.column, 3);
    t = tok.Next();
    EXPECT_EQ(t.text, "x");
    EXPECT_EQ(t.column, 11);
    EXPECT_EQ(tok.Next().kind, Token::Kind::kNewline);
    t = tok.Next();
    EXPECT_EQ(t.text, "limits");
    EXPECT_EQ(t.line, 3);
    t = tok.Next();
    EXPECT_EQ(t.kind, Token::Kind::kLParen);
    EXPECT_EQ(t.column, 8);
    EXPECT_EQ(tok.Next().text, "-1.5");
    EXPECT_EQ(tok.Next().text, "inf");
    EXPECT_EQ(tok.Next().kind, Token::Kind::kRParen);
    EXPECT_EQ(tok.Next().kind, Token::Kind::kNewline);
    EXPECT_EQ(tok.Next().kind, Token::Kind::kEnd);
    EXPECT_EQ(tok.Next().kind, Token::Kind::kEnd);
}

TEST(ParseNumber, AcceptsExponentsAndRejectsJunk) {
    double v = 0;
    EXPECT_TRUE(ParseNumber("7.62852e-016", &v));
    EXPECT_DOUBLE_EQ(v, 7.62852e-16);
    EXPECT_TRUE(ParseNumber("+3", &v));
    EXPECT_DOUBLE_EQ(v, 3);
    EXPECT_TRUE(ParseNumber("-inf", &v));
    EXPECT_TRUE(std::isinf(v));
    EXPECT_FALSE(ParseNumber("1.2.3", &v));
    EXPECT_FALSE(ParseNumber("12abc", &v));
    EXPECT_FALSE(ParseNumber("", &v));
    EXPECT_FALSE(ParseNumber("1,5", &v));
}

TEST(Quoted, EscapesBinaryAndTruncates) {
    EXPECT_EQ(Quoted("ab\x01"), "'ab\\x01'");
    EXPECT_EQ(Quoted(std::string(50, 'z')), "'" + std::string(40, 'z') + "...'");
}

}  // namespace
}  // namespace mocap::acclaim
