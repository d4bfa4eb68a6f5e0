// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/tokenizer.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace mocap::acclaim {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

}  // namespace

Token Tokenizer::Next() {
    if (has_peeked_) {
        has_peeked_ = false;
        return peeked_;
    }
    return Scan();
}

Token Tokenizer::Peek() {
    if (!has_peeked_) {
        peeked_ = Scan();
        has_peeked_ = true;
    }
    return peeked_;
}

void Tokenizer::SkipLine() {
    if (has_peeked_) {
        has_peeked_ = false;
        if (peeked_.ends_line()) return;
    }
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) {
        ++pos_;
        ++line_;
        line_start_ = pos_;
    }
}

Token Tokenizer::Scan() {
    for (;;) {
        while (pos_ < text_.size() && IsSpace(text_[pos_])) ++pos_;
        if (pos_ < text_.size() && text_[pos_] == '#') {
            while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
            continue;
        }
        break;
    }
    Token token;
    token.line = line_;
    token.column = static_cast<int>(pos_ - line_start_) + 1;
    if (pos_ >= text_.size()) {
        token.kind = Token::Kind::kEnd;
        return token;
    }
    const char c = text_[pos_];
    if (c == '\n') {
        token.kind = Token::Kind::kNewline;
        ++pos_;
        ++line_;
        line_start_ = pos_;
        return token;
    }
    if (c == '(' || c == ')') {
        token.kind = c == '(' ? Token::Kind::kLParen : Token::Kind::kRParen;
        token.text = text_.substr(pos_, 1);
        ++pos_;
        return token;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size()) {
        const char d = text_[pos_];
        if (IsSpace(d) || d == '\n' || d == '(' || d == ')') break;
        ++pos_;
    }
    token.kind = Token::Kind::kWord;
    token.text = text_.substr(start, pos_ - start);
    return token;
}

bool ParseNumber(std::string_view text, double* value) {
    if (text.empty()) return false;
    const char* first = text.data();
    const char* last = first + text.size();
    if (*first == '+') ++first;  // from_chars rejects a leading '+'
    const auto result = std::from_chars(first, last, *value);
    return result.ec == std::errc() && result.ptr == last;
}

bool ParseInteger(std::string_view text, long long* value) {
    if (text.empty()) return false;
    const char* first = text.data();
    const char* last = first + text.size();
    if (*first == '+') ++first;
    const auto result = std::from_chars(first, last, *value);
    return result.ec == std::errc() && result.ptr == last;
}

bool IsOutOfRangeNumber(std::string_view text, bool integer) {
    if (text.empty()) return false;
    const char* first = text.data();
    const char* last = first + text.size();
    if (*first == '+') ++first;
    std::errc ec;
    const char* end;
    if (integer) {
        long long value = 0;
        const auto result = std::from_chars(first, last, value);
        ec = result.ec;
        end = result.ptr;
    } else {
        double value = 0;
        const auto result = std::from_chars(first, last, value);
        ec = result.ec;
        end = result.ptr;
    }
    return ec == std::errc::result_out_of_range && end == last;
}

bool KeywordIs(std::string_view token, std::string_view lower_keyword) {
    if (token.size() != lower_keyword.size()) return false;
    for (std::size_t i = 0; i < token.size(); ++i) {
        char c = token[i];
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
        if (c != lower_keyword[i]) return false;
    }
    return true;
}

std::string Quoted(std::string_view text) {
    constexpr std::size_t kMaxShown = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < text.size() && i < kMaxShown; ++i) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c >= 0x20 && c < 0x7f) {
            out += static_cast<char>(c);
        } else {
            out += fmt::format("\\x{:02x}", c);
        }
    }
    if (text.size() > kMaxShown) out += "...";
    out += "'";
    return out;
}

std::string Describe(const Token& token) {
    switch (token.kind) {
        case Token::Kind::kEnd:
            return "end of file";
        case Token::Kind::kNewline:
            return "end of line";
        default:
            return Quoted(token.text);
    }
}

core::Expected<double> NumberAt(const Tokenizer& tokenizer, const Token& token,
                                std::string_view what, bool allow_infinite) {
    auto error = [&](std::string message) {
        return core::Error(core::ErrorKind::kInput, tokenizer.Loc(token), std::move(message));
    };
    double value = 0;
    if (token.is_word() && IsOutOfRangeNumber(token.text)) {
        return error(fmt::format("{} is {}, out of range (expected a finite number)", what,
                                 Quoted(token.text)));
    }
    if (!token.is_word() || !ParseNumber(token.text, &value)) {
        return error(fmt::format("expected a number for {}, found {}", what, Describe(token)));
    }
    if (std::isnan(value) || (!allow_infinite && !std::isfinite(value))) {
        return error(fmt::format("{} is {} (expected a finite number)", what, Quoted(token.text)));
    }
    return value;
}

}  // namespace mocap::acclaim
