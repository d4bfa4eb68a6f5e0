// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Whole-file text input with a size limit, and safe output files.
//
// An output path is resolved first (ResolveOutput) to one of three kinds of target:
//  - a new or existing regular file (a symbolic link is followed to the file it names, which is
//    replaced; the link stays): written to a temporary file beside it ("DIR/.NAME.tmp-PID-N") and
//    renamed onto it only when complete, so a failed or interrupted run never leaves a
//    half-written file under the requested name and never damages an existing one. An existing
//    file this user may not write (mode 444) is refused and kept, as cp refuses it;
//  - an existing character device or FIFO (/dev/null, /dev/full, a named pipe, a link to
//    /proc/self/fd/1): written straight into it, never replaced; its write errors (ENOSPC on
//    /dev/full, EPIPE when a reader goes away) are output errors;
//  - "-", standard output.
// Directories, block devices, sockets and dangling links are refused. OutputFile (text) writes
// through this; libraries that write by name (images, video) write a temporary file from
// StagingPath() and put it in place with CommitStaged().
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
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
// Fails (ErrorKind::kOutput, naming `path`) if `path` is the same file on disk as one of `inputs`
// (under any name: a link, "./x"). Part of CheckOutputPath; callable on its own.
Expected<void> CheckNotAnInput(const std::string& path, std::span<const std::string> inputs);

Expected<void> CheckOutputPath(const std::string& path, std::span<const std::string> inputs = {});

// True when `path` is `folder` or lies under it, links resolved as far as they exist (false when
// either is empty).
bool IsWithin(const std::string& path, const std::string& folder);

// True when `path` names what standard output is (/dev/stdout, /proc/self/fd/1, a file stdout is
// redirected to).
bool IsStandardOutput(const std::string& path);

// A fresh name for a temporary file beside `path`: "DIR/.NAME.tmp-PID-N" followed by `suffix`
// (e.g. the extension, for libraries that choose a format by name); unique within the process.
// The name part is shortened (bytes cut from the end of NAME) so the whole fits NAME_MAX (255
// bytes): a legal 255-byte output name gets a legal temporary name.
std::string TempPathBeside(const std::string& path, std::string_view suffix = {});

// The process id in `name` (a file name in `path`'s folder) when it is a name TempPathBeside(path,
// suffix) gives for some suffix: ".NAME.tmp-PID-N" then nothing or a suffix starting with '.'
// (NAME in full, not shortened); nullopt for any other name. For cleaning up after a killed run.
std::optional<long> TempFileProcess(std::string_view name, const std::string& path);

// What an output path names now, and so how it is written (see the top of this file).
struct OutputTarget {
    enum class Kind {
        kFile,    // a regular file, new or existing: a temporary file renamed onto `file`
        kStream,  // an existing character device or FIFO: written straight into it
        kStdout,  // "-"
    };
    Kind kind = Kind::kFile;
    std::string path;       // as given (for messages)
    std::string file;       // kFile: the name renamed onto (a link's target); else `path`
    bool replaces = false;  // kFile: an existing file is replaced
    unsigned mode = 0644;   // kFile: the permission bits the new file gets (the replaced file's)
};

// Resolves `path` (see the top of this file) and checks it as CheckOutputPath does. Fails with
// ErrorKind::kOutput naming `path`: one of `inputs`, a directory, a missing directory, a dangling
// link, a block device or socket, or an existing file this user may not write.
Expected<OutputTarget> ResolveOutput(const std::string& path,
                                     std::span<const std::string> inputs = {});

// A fresh temporary name to write `target` through: beside `target.file` for a regular file (so
// the rename stays on one file system), in $TMPDIR (or /tmp) for a device, FIFO or stdout.
std::string StagingPath(const OutputTarget& target, std::string_view suffix = {});

// Writes `bytes` to a new file `path` (mode 0666 less the umask, as fopen makes files; an
// existing file is refused), checking every write and the close. A short write (a full disk, a
// file-size limit) fails with ErrorKind::kOutput naming `path`, and the file is removed. Not
// atomic: for a temporary name, put in place afterwards (CommitStaged, rename).
Expected<void> WriteNewFile(const std::string& path, std::span<const std::uint8_t> bytes);

// Puts the finished temporary file `temp` in place: a regular file is synced, given
// `target.mode` and renamed onto `target.file`; for a device, FIFO or stdout its bytes are copied
// in (waiting for a FIFO's reader, see SetInterruptCheck). `temp` is gone afterwards either way.
Expected<void> CommitStaged(const std::string& temp, const OutputTarget& target);

// While set, waiting for a FIFO's reader to open it stops once `check` returns a signal number
// (ErrorKind::kInterrupted); pipeline::InterruptGuard sets it. Without it the wait is an open(2)
// that blocks, as a shell's redirection does, and SIGINT ends the process.
void SetInterruptCheck(int (*check)());

// The signal the interrupt check reports (0: none, or no check set), for long reads that stop
// between chunks.
int PendingInterrupt();

// "SIGTERM" or "SIGINT", for messages about the signal an interrupt check reported.
std::string SignalName(int signal);

// True when `path` ends in `extension` (".bvh"), in any case.
bool HasExtension(std::string_view path, std::string_view extension);

class OutputFile {
  public:
    // Resolves `path` (ResolveOutput) and opens a temporary file beside it, or opens the device
    // or FIFO itself. Fails with ErrorKind::kOutput if the directory does not exist or is not
    // writable, if `path` names one of `inputs` (the same file on disk: an output must never
    // overwrite an input), or as ResolveOutput fails. The path "-" means standard output
    // (written directly; Commit() only flushes).
    static Expected<OutputFile> Create(const std::string& path,
                                       std::span<const std::string> inputs = {});

    OutputFile(OutputFile&& other) noexcept;
    OutputFile& operator=(OutputFile&& other) noexcept;
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;
    ~OutputFile();

    // Buffered write; errors are remembered and reported by Commit().
    void Write(std::string_view bytes);

    // Flushes and syncs what was written, and reports any write error (then, as Commit, the
    // temporary file is removed). The file stays under its temporary name until Commit: outputs
    // that belong together (an AMC and its ASF) are each flushed before either is committed.
    Expected<void> Flush();

    // Flushes, syncs and renames the temporary file onto the target (a device, FIFO or stdout:
    // flushes, and reports any write error). After a failure the temporary file is removed and
    // the target is untouched.
    Expected<void> Commit();

    const std::string& path() const { return path_; }

  private:
    OutputFile() = default;
    void Discard();

    std::string path_;       // the requested name
    OutputTarget target_;    // what it names
    std::string temp_path_;  // the file being written; empty for a device, FIFO or stdout
    std::FILE* file_ = nullptr;
    bool write_failed_ = false;
    int write_errno_ = 0;
};

}  // namespace mocap::core
