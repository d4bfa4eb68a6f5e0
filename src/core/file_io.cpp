// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/file_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iterator>
#include <vector>

#include "core/crash_cleanup.h"

namespace mocap::core {
namespace {

Error InputError(const std::string& path, const std::string& what) {
    return Error(ErrorKind::kInput, FileLoc{path, 0, 0}, what);
}

Error OutputError(const std::string& path, const std::string& what) {
    return Error(ErrorKind::kOutput, FileLoc{path, 0, 0}, what);
}

}  // namespace

namespace {

std::string_view FileKindName(unsigned mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

// Opens `path` for reading without blocking on a FIFO (O_NONBLOCK, cleared again once fstat has
// shown a regular file). On success the caller owns the descriptor.
Expected<int> OpenRegularFile(const std::string& path, std::string_view expected, struct stat* st) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) return InputError(path, fmt::format("cannot open: {}", std::strerror(errno)));
    const bool stat_ok = fstat(fd, st) == 0;
    if (!stat_ok || !S_ISREG(st->st_mode)) {
        const std::string kind(stat_ok ? FileKindName(st->st_mode) : "unreadable");
        ::close(fd);
        return InputError(path, fmt::format("is {} (expected {})", kind, expected));
    }
    const int flags = fcntl(fd, F_GETFL);
    if (flags >= 0) (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
    return fd;
}

}  // namespace

Expected<std::uint64_t> CheckInputFile(const std::string& path, std::string_view expected) {
    struct stat st {};
    MOCAP_ASSIGN_OR_RETURN(const int fd, OpenRegularFile(path, expected, &st));
    ::close(fd);
    return static_cast<std::uint64_t>(st.st_size);
}

Expected<std::string> ReadTextFile(const std::string& path, std::uint64_t max_bytes) {
    struct stat st {};
    MOCAP_ASSIGN_OR_RETURN(const int fd, OpenRegularFile(path, "a text file", &st));
    std::FILE* f = fdopen(fd, "rb");
    if (!f) {
        ::close(fd);
        return InputError(path, fmt::format("cannot open: {}", std::strerror(errno)));
    }
    if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
        std::fclose(f);
        return InputError(path, fmt::format("file is {} bytes, over the limit of {} bytes",
                                            st.st_size, max_bytes));
    }
    std::string text(static_cast<std::size_t>(st.st_size), '\0');
    const std::size_t got = std::fread(text.data(), 1, text.size(), f);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) return InputError(path, "read error");
    text.resize(got);
    return text;
}

namespace {

std::atomic<int (*)()> g_interrupt_check{nullptr};

// Blocks SIGPIPE in this thread while alive, so writing into a pipe or FIFO whose reader went away
// fails with EPIPE (an output error) instead of killing the process; a SIGPIPE raised meanwhile is
// consumed before the old mask comes back.
class SigpipeBlock {
  public:
    SigpipeBlock() {
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, SIGPIPE);
        pthread_sigmask(SIG_BLOCK, &set, &old_);
    }
    ~SigpipeBlock() {
        if (sigismember(&old_, SIGPIPE)) return;  // it was blocked before: leave it pending
        sigset_t set;
        sigemptyset(&set);
        sigaddset(&set, SIGPIPE);
        const timespec zero{};
        while (sigtimedwait(&set, nullptr, &zero) > 0) {
        }
        pthread_sigmask(SIG_SETMASK, &old_, nullptr);
    }
    SigpipeBlock(const SigpipeBlock&) = delete;
    SigpipeBlock& operator=(const SigpipeBlock&) = delete;

  private:
    sigset_t old_;
};

// Opens an existing device or FIFO for writing. A FIFO is opened once a reader has it open: with
// an interrupt check set, by polling (so SIGINT/SIGTERM stop the wait); else by a blocking open.
Expected<int> OpenStream(const OutputTarget& target) {
    constexpr int kFlags = O_WRONLY | O_CLOEXEC | O_NOCTTY;
    struct stat st {};
    const bool fifo = stat(target.file.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
    int (*check)() = g_interrupt_check.load();
    if (fifo && check) {
        for (;;) {
            const int fd = ::open(target.file.c_str(), kFlags | O_NONBLOCK);
            if (fd >= 0) {
                const int flags = fcntl(fd, F_GETFL);
                if (flags >= 0) (void)fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
                return fd;
            }
            if (errno != ENXIO) break;  // ENXIO: no reader yet
            if (const int signal = check()) {
                return Error(ErrorKind::kInterrupted,
                             fmt::format("interrupted by {} while waiting for a reader of the "
                                         "FIFO '{}'; no output was written",
                                         SignalName(signal), target.path));
            }
            usleep(10000);
        }
    } else {
        const int fd = ::open(target.file.c_str(), kFlags);
        if (fd >= 0) return fd;
    }
    return OutputError(target.path, fmt::format("cannot open: {}", std::strerror(errno)));
}

// Writes all of `bytes` to `fd`; false with errno set on failure.
bool WriteAll(int fd, const char* bytes, std::size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(fd, bytes, size);
        if (n < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        bytes += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

std::string TempDirectory() {
    const char* dir = std::getenv("TMPDIR");
    return dir && *dir ? std::string(dir) : std::string("/tmp");
}

}  // namespace

void SetInterruptCheck(int (*check)()) { g_interrupt_check.store(check); }

std::string SignalName(int signal) { return signal == SIGTERM ? "SIGTERM" : "SIGINT"; }

int PendingInterrupt() {
    int (*check)() = g_interrupt_check.load();
    return check ? check() : 0;
}

Expected<void> CheckNotAnInput(const std::string& path, std::span<const std::string> inputs) {
    std::error_code ec;
    for (const std::string& input : inputs) {
        if (std::filesystem::equivalent(path, input, ec)) {
            return OutputError(path, fmt::format("output is the same file as the input '{}' "
                                                 "(expected a different output path)",
                                                 input));
        }
    }
    return {};
}

Expected<OutputTarget> ResolveOutput(const std::string& path, std::span<const std::string> inputs) {
    namespace fs = std::filesystem;
    OutputTarget target;
    target.path = path;
    target.file = path;
    if (path == "-") {
        target.kind = OutputTarget::Kind::kStdout;
        return target;
    }
    MOCAP_TRY(CheckNotAnInput(path, inputs));
    std::error_code ec;
    struct stat link {};
    if (lstat(path.c_str(), &link) != 0) {
        const int err = errno;
        const fs::path p(path);
        const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
        if (err == EACCES) {  // a folder on the way is closed
            return OutputError(path, fmt::format("cannot create a file in '{}': {}", dir.string(),
                                                 std::strerror(err)));
        }
        if (err != ENOENT) {
            return OutputError(path, fmt::format("cannot open: {}", std::strerror(err)));
        }
        if (!fs::is_directory(dir, ec)) {
            return OutputError(path, fmt::format("directory '{}' does not exist", dir.string()));
        }
        return target;  // a new file
    }
    struct stat st = link;
    if (S_ISLNK(link.st_mode) && stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) {
            return OutputError(path,
                               "is a dangling symbolic link (expected a link to an existing "
                               "file, or a path that is not a link)");
        }
        return OutputError(path, fmt::format("cannot follow the link: {}", std::strerror(errno)));
    }
    if (S_ISDIR(st.st_mode)) return OutputError(path, "is a directory (expected a file path)");
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
        target.kind = OutputTarget::Kind::kStream;
        return target;
    }
    if (!S_ISREG(st.st_mode)) {
        return OutputError(path, fmt::format("is {} (expected a regular file, a character device "
                                             "or a FIFO)",
                                             FileKindName(st.st_mode)));
    }
    if (S_ISLNK(link.st_mode)) {
        const fs::path resolved = fs::canonical(path, ec);
        if (ec) {
            return OutputError(path, fmt::format("cannot follow the link: {}", ec.message()));
        }
        target.file = resolved.string();
    }
    // As cp does: an existing file this user may not open for writing is refused, and kept.
    if (faccessat(AT_FDCWD, target.file.c_str(), W_OK, AT_EACCESS) != 0) {
        return OutputError(path, fmt::format("cannot replace the existing file: {} (it is kept)",
                                             std::strerror(errno)));
    }
    target.replaces = true;
    target.mode = st.st_mode & 07777;
    return target;
}

Expected<void> CheckOutputPath(const std::string& path, std::span<const std::string> inputs) {
    MOCAP_TRY(ResolveOutput(path, inputs));
    return {};
}

// What a temporary name holds after ".NAME": this marker, then "PID-N", then the suffix.
constexpr std::string_view kTempMarker = ".tmp-";

std::string TempPathBeside(const std::string& path, std::string_view suffix) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    static std::atomic<unsigned> counter{0};
    const std::string tail =
        fmt::format("{}{}-{}{}", kTempMarker, static_cast<long>(getpid()), counter++, suffix);
    NoteTempDirectory(dir.string());
    std::string name = target.filename().string();
    constexpr std::size_t kNameMax = NAME_MAX;  // bytes in one path component
    const std::size_t room = kNameMax > tail.size() + 1 ? kNameMax - tail.size() - 1 : 1;
    if (name.size() > room) name.resize(room);
    return (dir / fmt::format(".{}{}", name, tail)).string();
}

std::optional<long> TempFileProcess(std::string_view name, const std::string& path) {
    const std::string prefix =
        fmt::format(".{}{}", std::filesystem::path(path).filename().string(), kTempMarker);
    if (name.substr(0, prefix.size()) != prefix) return std::nullopt;
    const std::string_view tail = name.substr(prefix.size());  // "PID-N[SUFFIX]"
    std::size_t i = 0;
    auto digits = [&] {
        const std::size_t start = i;
        while (i < tail.size() && std::isdigit(static_cast<unsigned char>(tail[i]))) ++i;
        return i > start;
    };
    if (!digits()) return std::nullopt;
    const long pid = std::strtol(std::string(tail.substr(0, i)).c_str(), nullptr, 10);
    if (i >= tail.size() || tail[i++] != '-' || !digits()) return std::nullopt;
    if (i < tail.size() && tail[i] != '.') return std::nullopt;
    return pid;
}

std::string StagingPath(const OutputTarget& target, std::string_view suffix) {
    if (target.kind == OutputTarget::Kind::kFile) return TempPathBeside(target.file, suffix);
    const std::string name = std::filesystem::path(target.path).filename().string();
    return TempPathBeside(
        (std::filesystem::path(TempDirectory()) / (name.empty() ? "stdout" : name)).string(),
        suffix);
}

Expected<void> WriteNewFile(const std::string& path, std::span<const std::uint8_t> bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
        return OutputError(path, fmt::format("cannot create the file: {}", std::strerror(errno)));
    }
    bool ok = WriteAll(fd, reinterpret_cast<const char*>(bytes.data()), bytes.size());
    int err = errno;
    if (::close(fd) != 0 && ok) {
        ok = false;
        err = errno;
    }
    if (!ok) {
        unlink(path.c_str());
        return OutputError(path, fmt::format("writing failed: {}", std::strerror(err)));
    }
    return {};
}

Expected<void> CommitStaged(const std::string& temp, const OutputTarget& target) {
    if (target.kind == OutputTarget::Kind::kFile) {
        const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
        bool ok = fd >= 0 && fsync(fd) == 0 && (!target.replaces || fchmod(fd, target.mode) == 0);
        int err = errno;
        if (fd >= 0) ::close(fd);
        if (ok && std::rename(temp.c_str(), target.file.c_str()) != 0) {
            ok = false;
            err = errno;
        }
        if (!ok) {
            unlink(temp.c_str());
            return OutputError(target.path, fmt::format("could not put the file in place: {}",
                                                        std::strerror(err)));
        }
        return {};
    }
    // A device, FIFO or stdout: the bytes are copied in. The temporary file is unlinked once
    // open, so nothing is left whatever happens next.
    const int in = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
    const int open_err = errno;
    unlink(temp.c_str());
    if (in < 0) {
        return OutputError(target.path, fmt::format("cannot reopen the finished output: {}",
                                                    std::strerror(open_err)));
    }
    int out = STDOUT_FILENO;
    if (target.kind == OutputTarget::Kind::kStream) {
        auto opened = OpenStream(target);
        if (!opened) {
            ::close(in);
            return opened.error();
        }
        out = *opened;
    } else {
        std::fflush(stdout);
    }
    const SigpipeBlock no_sigpipe;
    std::vector<char> buffer(std::size_t{1} << 16);
    int err = 0;
    for (;;) {
        const ssize_t n = ::read(in, buffer.data(), buffer.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n < 0) err = errno;
            break;
        }
        if (!WriteAll(out, buffer.data(), static_cast<std::size_t>(n))) {
            err = errno;
            break;
        }
    }
    ::close(in);
    if (out != STDOUT_FILENO && ::close(out) != 0 && err == 0) err = errno;
    if (err != 0) {
        return OutputError(target.kind == OutputTarget::Kind::kStdout ? "<stdout>" : target.path,
                           fmt::format("write failed: {}", std::strerror(err)));
    }
    return {};
}

Expected<OutputFile> OutputFile::Create(const std::string& path,
                                        std::span<const std::string> inputs) {
    OutputFile out;
    out.path_ = path;
    MOCAP_ASSIGN_OR_RETURN(out.target_, ResolveOutput(path, inputs));
    if (out.target_.kind == OutputTarget::Kind::kStdout) {
        out.file_ = stdout;
        return out;
    }
    if (out.target_.kind == OutputTarget::Kind::kStream) {
        MOCAP_ASSIGN_OR_RETURN(const int fd, OpenStream(out.target_));
        out.file_ = fdopen(fd, "wb");
        if (!out.file_) {
            ::close(fd);
            return OutputError(path, "cannot open the output");
        }
        return out;
    }
    const std::filesystem::path target(out.target_.file);
    const std::string dir =
        target.has_parent_path() ? target.parent_path().string() : std::string(".");
    out.temp_path_ = TempPathBeside(out.target_.file);
    const int fd =
        ::open(out.temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, out.target_.mode);
    if (fd < 0) {
        const int err = errno;
        out.temp_path_.clear();
        return OutputError(
            path, fmt::format("cannot create a file in '{}': {}", dir, std::strerror(err)));
    }
    if (out.target_.replaces) (void)fchmod(fd, out.target_.mode);  // the replaced file's mode
    out.file_ = fdopen(fd, "wb");
    if (!out.file_) {
        ::close(fd);
        unlink(out.temp_path_.c_str());
        out.temp_path_.clear();
        return OutputError(path, "cannot open the temporary output file");
    }
    return out;
}

OutputFile::OutputFile(OutputFile&& other) noexcept { *this = std::move(other); }

OutputFile& OutputFile::operator=(OutputFile&& other) noexcept {
    if (this != &other) {
        Discard();
        path_ = std::move(other.path_);
        target_ = std::move(other.target_);
        temp_path_ = std::move(other.temp_path_);
        file_ = other.file_;
        write_failed_ = other.write_failed_;
        write_errno_ = other.write_errno_;
        other.file_ = nullptr;
        other.temp_path_.clear();
    }
    return *this;
}

OutputFile::~OutputFile() { Discard(); }

void OutputFile::Discard() {
    if (file_ && file_ != stdout) {
        const SigpipeBlock no_sigpipe;
        std::fclose(file_);
    }
    file_ = nullptr;
    if (!temp_path_.empty()) unlink(temp_path_.c_str());
    temp_path_.clear();
}

void OutputFile::Write(std::string_view bytes) {
    if (!file_ || write_failed_ || bytes.empty()) return;
    const SigpipeBlock no_sigpipe;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
        write_failed_ = true;
        write_errno_ = errno;
    }
}

bool HasExtension(std::string_view path, std::string_view extension) {
    if (path.size() < extension.size()) return false;
    const std::string_view end = path.substr(path.size() - extension.size());
    return std::equal(end.begin(), end.end(), extension.begin(), [](char a, char b) {
        return std::tolower(static_cast<unsigned char>(a)) ==
               std::tolower(static_cast<unsigned char>(b));
    });
}

Expected<void> OutputFile::Flush() {
    if (!file_) return OutputError(path_, "output already committed or discarded");
    const SigpipeBlock no_sigpipe;
    bool ok = !write_failed_ && std::fflush(file_) == 0;
    int err = write_failed_ ? write_errno_ : errno;
    if (ok && file_ != stdout && !temp_path_.empty() && fsync(fileno(file_)) != 0) {
        ok = false;
        err = errno;
    }
    if (ok) return {};
    const bool to_stdout = file_ == stdout;
    Discard();
    return OutputError(to_stdout ? "<stdout>" : path_,
                       fmt::format("write failed: {}", std::strerror(err)));
}

Expected<void> OutputFile::Commit() {
    if (!file_) return OutputError(path_, "output already committed or discarded");
    const SigpipeBlock no_sigpipe;
    if (file_ == stdout) {
        file_ = nullptr;
        const bool ok = !write_failed_ && std::fflush(stdout) == 0;
        const int err = write_failed_ ? write_errno_ : errno;
        if (!ok) {
            return OutputError("<stdout>", fmt::format("write failed: {}", std::strerror(err)));
        }
        return {};
    }
    bool ok = !write_failed_ && std::fflush(file_) == 0;
    int err = write_failed_ ? write_errno_ : errno;
    const bool stream = temp_path_.empty();  // a device or FIFO: nothing to sync or rename
    if (ok && !stream && fsync(fileno(file_)) != 0) {
        ok = false;
        err = errno;
    }
    if (std::fclose(file_) != 0 && ok) {
        ok = false;
        err = errno;
    }
    file_ = nullptr;
    if (ok && !stream && std::rename(temp_path_.c_str(), target_.file.c_str()) != 0) {
        ok = false;
        err = errno;
    }
    if (!ok) {
        Discard();
        return OutputError(path_, fmt::format("write failed: {}", std::strerror(err)));
    }
    temp_path_.clear();
    return {};
}

bool IsWithin(const std::string& path, const std::string& folder) {
    if (path.empty() || folder.empty()) return false;
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::weakly_canonical(path, ec);
    const std::filesystem::path f = std::filesystem::weakly_canonical(folder, ec);
    const auto [end, rest] = std::mismatch(f.begin(), f.end(), p.begin(), p.end());
    (void)rest;
    return end == f.end() || (std::next(end) == f.end() && end->empty());  // "dir/" ends in ""
}

bool IsStandardOutput(const std::string& path) {
    struct stat out {
    }, named{};
    return ::fstat(STDOUT_FILENO, &out) == 0 && ::stat(path.c_str(), &named) == 0 &&
           out.st_dev == named.st_dev && out.st_ino == named.st_ino;
}

}  // namespace mocap::core
