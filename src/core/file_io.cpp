// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/file_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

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
    if (fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
        const std::string kind(fstat(fd, st) == 0 ? FileKindName(st->st_mode) : "unreadable");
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

Expected<void> CheckOutputPath(const std::string& path, std::span<const std::string> inputs) {
    namespace fs = std::filesystem;
    std::error_code ec;
    for (const std::string& input : inputs) {
        if (fs::equivalent(path, input, ec)) {
            return OutputError(path, fmt::format("output is the same file as the input '{}' "
                                                 "(expected a different output path)",
                                                 input));
        }
    }
    if (fs::is_directory(path, ec)) {
        return OutputError(path, "is a directory (expected a file path)");
    }
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec)) {
        return OutputError(path, fmt::format("directory '{}' does not exist", dir.string()));
    }
    return {};
}

std::string TempPathBeside(const std::string& path, std::string_view suffix) {
    namespace fs = std::filesystem;
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    static std::atomic<unsigned> counter{0};
    return (dir / fmt::format(".{}.tmp-{}-{}{}", target.filename().string(),
                              static_cast<long>(getpid()), counter++, suffix))
        .string();
}

Expected<OutputFile> OutputFile::Create(const std::string& path,
                                        std::span<const std::string> inputs) {
    OutputFile out;
    out.path_ = path;
    if (path == "-") {
        out.file_ = stdout;
        return out;
    }
    MOCAP_TRY(CheckOutputPath(path, inputs));
    const std::filesystem::path target(path);
    const std::string dir =
        target.has_parent_path() ? target.parent_path().string() : std::string(".");
    out.temp_path_ = TempPathBeside(path);
    const int fd = open(out.temp_path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        const int err = errno;
        out.temp_path_.clear();
        return OutputError(
            path, fmt::format("cannot create a file in '{}': {}", dir, std::strerror(err)));
    }
    out.file_ = fdopen(fd, "wb");
    if (!out.file_) {
        close(fd);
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
    if (file_ && file_ != stdout) std::fclose(file_);
    file_ = nullptr;
    if (!temp_path_.empty()) unlink(temp_path_.c_str());
    temp_path_.clear();
}

void OutputFile::Write(std::string_view bytes) {
    if (!file_ || write_failed_ || bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
        write_failed_ = true;
        write_errno_ = errno;
    }
}

Expected<void> OutputFile::Commit() {
    if (!file_) return OutputError(path_, "output already committed or discarded");
    if (file_ == stdout) {
        file_ = nullptr;
        if (std::fflush(stdout) != 0 || write_failed_) {
            return OutputError("<stdout>", "write to standard output failed");
        }
        return {};
    }
    bool ok = !write_failed_ && std::fflush(file_) == 0;
    int err = write_failed_ ? write_errno_ : errno;
    if (ok && fsync(fileno(file_)) != 0) {
        ok = false;
        err = errno;
    }
    if (std::fclose(file_) != 0 && ok) {
        ok = false;
        err = errno;
    }
    file_ = nullptr;
    if (ok && std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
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

}  // namespace mocap::core
