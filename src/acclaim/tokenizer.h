// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Tokenizer for the Acclaim text formats (ASF and AMC). Splits a text held elsewhere (the caller
// owns it and keeps it alive) into words, parentheses and line ends, tracking 1-based line and
// byte column. Whitespace is spaces, tabs, CR (so CRLF files read like LF) and form feeds; `#`
// at the start of a token comments out the rest of the line. Allocation-free.
#pragma once

#include <string>
#include <string_view>

#include "core/error.h"
#include "core/expected.h"

namespace mocap::acclaim {

struct Token {
    enum class Kind { kWord, kLParen, kRParen, kNewline, kEnd };
    Kind kind = Kind::kEnd;
    std::string_view text;  // the word; "(" / ")"; empty for kNewline and kEnd
    int line = 0;
    int column = 0;

    bool is_word() const { return kind == Kind::kWord; }
    bool ends_line() const { return kind == Kind::kNewline || kind == Kind::kEnd; }
};

class Tokenizer {
  public:
    Tokenizer(std::string_view text, std::string filename)
        : text_(text), filename_(std::move(filename)) {}

    Token Next();
    Token Peek();

    // Skips the rest of the current line (up to and including its newline).
    void SkipLine();

    core::FileLoc Loc(const Token& token) const { return {filename_, token.line, token.column}; }
    const std::string& filename() const { return filename_; }

  private:
    Token Scan();

    std::string_view text_;
    std::string filename_;
    std::size_t pos_ = 0;
    int line_ = 1;
    std::size_t line_start_ = 0;
    bool has_peeked_ = false;
    Token peeked_;
};

// Full-token number parsing (locale-independent). ParseNumber accepts "inf"/"nan" forms, so
// callers check std::isfinite where only finite values make sense.
bool ParseNumber(std::string_view text, double* value);
bool ParseInteger(std::string_view text, long long* value);
// True when `text` is a well-formed number too large for ParseNumber ("1e400") or, with
// `integer`, an integer too large for ParseInteger ("99999999999999999999").
bool IsOutOfRangeNumber(std::string_view text, bool integer = false);

// Case-insensitive ASCII comparison of a token with a lower-case keyword.
bool KeywordIs(std::string_view token, std::string_view lower_keyword);

// `text` quoted for an error message: non-printable bytes as \xNN, cut to 40 characters.
std::string Quoted(std::string_view text);

// What a token looks like in "found ..." messages: 'word', '(', end of line, end of file.
std::string Describe(const Token& token);

// The number `token` holds, as the value of `what`; else an Error (kInput) located at it:
// "WHAT is '1e400', out of range", "expected a number for WHAT, found ...", or "WHAT is 'nan'
// (expected a finite number)". Infinities are accepted only with `allow_infinite`.
core::Expected<double> NumberAt(const Tokenizer& tokenizer, const Token& token,
                                std::string_view what, bool allow_infinite = false);

}  // namespace mocap::acclaim
