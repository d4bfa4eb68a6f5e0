// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The project's one error model for recoverable failures (bad file, bad flag, unwritable output).
// A failure is a value: an Error with a kind (which picks the CLI exit code), a message saying what
// is wrong and what was expected, and, where it concerns a text file, the FileLoc it points at.
// Nothing throws across modules; functions return Expected<T> (core/expected.h).
#pragma once

#include <string>
#include <string_view>

namespace mocap::core {

// A position in a text file. Lines and columns are 1-based; column counts bytes from the line start
// (tabs count as one). line == 0 means "the whole file" (for example an empty file).
struct FileLoc {
    std::string file;
    int line = 0;
    int column = 0;
};

// What kind of failure; app/ maps each to a documented exit code.
enum class ErrorKind {
    kUsage,        // bad command line: unknown flag, bad value, conflicting options
    kInput,        // an input file is missing, unreadable or malformed
    kOutput,       // an output could not be written
    kGl,           // no OpenGL context, or the GL failed (shader compile, framebuffer, GL error)
    kInterrupted,  // stopped by SIGINT or SIGTERM before finishing (no partial output kept)
    kInternal,     // a bug or an impossible state reached; should never be seen
};

class Error {
  public:
    Error(ErrorKind kind, std::string message) : kind_(kind), message_(std::move(message)) {}
    Error(ErrorKind kind, FileLoc loc, std::string message)
        : kind_(kind), loc_(std::move(loc)), has_loc_(true), message_(std::move(message)) {}

    ErrorKind kind() const { return kind_; }
    const FileLoc& loc() const { return loc_; }
    bool has_loc() const { return has_loc_; }
    const std::string& message() const { return message_; }

    // "FILE:LINE:COL: message" (or "FILE: message" for line 0, or just the message without a
    // location): the form the CLI prints after "error: ".
    std::string ToString() const;

  private:
    ErrorKind kind_;
    FileLoc loc_;
    bool has_loc_ = false;
    std::string message_;
};

// `text` with its control characters (a line break in a file name, a NUL) shown as \xNN, so that
// a message holding it stays one line.
std::string OneLine(std::string_view text);

}  // namespace mocap::core
