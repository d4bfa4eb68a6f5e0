// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Whole-file text input with a size limit, and safe output files.
//
// OutputFile writes to a temporary file beside the target ("DIR/.NAME.tmp-PID-N") and renames it
// over the target only in Commit(), so a failed or interrupted run never leaves a half-written file
// under the requested name and never damages an existing one. If the object is destroyed without a
// successful Commit(), the temporary file is removed.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

#include "core/expected.h"

namespace mocap::core {

// Default cap on one text input (ASF, AMC, scene file): 1 GiB. A 10-minute 120 fps CMU AMC is
// about 60 MB, so this only stops absurd inputs before they exhaust memory.
inline constexpr std::uint64_t kMaxTextFileBytes = std::uint64_t{1} << 30;

// Reads the whole file. Fails (ErrorKind::kInput, naming the path) if it is missing, not a regular
// file, unreadable, or larger than max_bytes.
Expected<std::string> ReadTextFile(const std::string& path,
                                   std::uint64_t max_bytes = kMaxTextFileBytes);

// Checks, without blocking on a FIFO or reading a device, that `path` is a regular file that can
// be opened for reading, and returns its size in bytes. Fails (ErrorKind::kInput, naming the path
// and its kind: "is a FIFO (expected <expected>)") otherwise. Every input a library opens by
// name (images, videos) goes through this first; symlinks are followed, so a link to /dev/zero
// is a character device.
Expected<std::uint64_t> CheckInputFile(const std::string& path, std::string_view expected);

// Checks that `path` may be written as an output: it is not one of `inputs` (the same file on
// disk), not a directory, and its directory exists. Fails with ErrorKind::kOutput naming `path`.
Expected<void> CheckOutputPath(const std::string& path, std::span<const std::string> inputs = {});

// A fresh name for a temporary file beside `path`: "DIR/.NAME.tmp-PID-N" followed by `suffix`
// (e.g. the extension, for libraries that choose a format by name); unique within the process.
std::string TempPathBeside(const std::string& path, std::string_view suffix = {});

class OutputFile {
  public:
    // Opens a temporary file beside `path`. Fails with ErrorKind::kOutput if the directory does
    // not exist or is not writable, or if `path` names one of `inputs` (the same file on disk):
    // an output must never overwrite an input. The path "-" means standard output (written
    // directly; Commit() only flushes).
    static Expected<OutputFile> Create(const std::string& path,
                                       std::span<const std::string> inputs = {});

    OutputFile(OutputFile&& other) noexcept;
    OutputFile& operator=(OutputFile&& other) noexcept;
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile();

    // Buffered write; errors are remembered and reported by Commit().
    void Write(std::string_view bytes);

    // Flushes, syncs and renames the temporary file onto the target. After a failure the
    // temporary file is removed and the target is untouched.
    Expected<void> Commit();

    const std::string& path() const { return path_; }

  private:
    OutputFile() = default;
    void Discard();

    std::string path_;       // the requested name
    std::string temp_path_;  // the file being written; empty for stdout
    std::FILE* file_ = nullptr;
    bool write_failed_ = false;
    int write_errno_ = 0;
};

}  // namespace mocap::core
