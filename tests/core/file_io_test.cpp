// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/file_io.h"

#include <fcntl.h>
#include <grp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/crash_cleanup.h"
#include "test_support.h"

namespace mocap::core {
namespace {

namespace fs = std::filesystem;

using testing::Slurp;

int CountEntries(const std::string& dir) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

TEST(ReadTextFile, Failures) {
    const std::string dir = testing::ScratchDir("read_text_file");
    {
        auto r = ReadTextFile(dir + "/missing.asf");
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().kind(), ErrorKind::kInput);
        EXPECT_NE(r.error().ToString().find("missing.asf: cannot open"), std::string::npos);
    }
    {
        auto r = ReadTextFile(dir);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().message(), "is a directory (expected a text file)");
    }
    {
        // A FIFO is refused at once, not waited on (no writer ever opens it).
        const std::string fifo = dir + "/fifo";
        ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
        auto r = ReadTextFile(fifo);
        ASSERT_FALSE(r);
        EXPECT_EQ(r.error().message(), "is a FIFO (expected a text file)");
        auto c = CheckInputFile(fifo, "an image");
        ASSERT_FALSE(c);
        EXPECT_EQ(c.error().message(), "is a FIFO (expected an image)");
        auto z = CheckInputFile("/dev/zero", "an image");
        ASSERT_FALSE(z);
        EXPECT_EQ(z.error().message(), "is a character device (expected an image)");
    }
    {
        std::ofstream(dir + "/big.txt") << std::string(100, 'x');
        auto r = ReadTextFile(dir + "/big.txt", 99);
        ASSERT_FALSE(r);
        EXPECT_NE(r.error().message().find("over the limit"), std::string::npos);
        auto ok = ReadTextFile(dir + "/big.txt", 100);
        ASSERT_TRUE(ok);
        EXPECT_EQ(ok->size(), 100u);
    }
}

TEST(OutputFile, CommitWritesTheTargetAndLeavesNoTemporary) {
    const std::string dir = testing::ScratchDir("output_commit");
    auto out = OutputFile::Create(dir + "/result.csv");
    ASSERT_TRUE(out);
    out->Write("hello\n");
    // Until the commit, the target does not exist.
    EXPECT_FALSE(fs::exists(dir + "/result.csv"));
    ASSERT_TRUE(out->Commit());
    EXPECT_EQ(Slurp(dir + "/result.csv"), "hello\n");
    EXPECT_EQ(CountEntries(dir), 1);
}

TEST(WriteNewFile, WritesTheBytesRefusesAnExistingFileAndReportsAShortWrite) {
    const std::string dir = testing::ScratchDir("write_new_file");
    const std::string path = dir + "/bytes.bin";
    const std::vector<std::uint8_t> bytes(100000, 7);
    ASSERT_TRUE(WriteNewFile(path, bytes));
    EXPECT_EQ(testing::Slurp(path), std::string(bytes.size(), '\7'));
    auto again = WriteNewFile(path, bytes);
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error().kind(), ErrorKind::kOutput);
    EXPECT_EQ(testing::Slurp(path), std::string(bytes.size(), '\7'));  // kept
    // A file-size limit stands in for a full disk: writes past 64 KiB fail with EFBIG.
    const std::string big = dir + "/big.bin";
    auto written = testing::WithFileSizeLimit(64 * 1024, [&] { return WriteNewFile(big, bytes); });
    ASSERT_FALSE(written);
    EXPECT_EQ(written.error().kind(), ErrorKind::kOutput);
    EXPECT_NE(written.error().ToString().find("File too large"), std::string::npos)
        << written.error().ToString();
    EXPECT_FALSE(std::filesystem::exists(big));
}

// A crash (here SIGSEGV and SIGABRT, raised in a child) removes the temporary files of outputs
// still being written, and the process still dies by the signal.
TEST(CrashCleanup, ACrashLeavesNoTemporaryFile) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "not installed under AddressSanitizer, which reports the crash itself";
#endif
    for (int signal : {SIGSEGV, SIGABRT}) {
        const std::string dir = testing::ScratchDir("crash_cleanup_" + std::to_string(signal));
        { std::ofstream(dir + "/out.txt") << "previous"; }
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            InstallCrashCleanup();
            auto out = OutputFile::Create(dir + "/out.txt");
            auto other = OutputFile::Create(dir + "/other.txt");
            if (!out || !other || testing::TempFilesIn(dir).size() != 2) _exit(2);
            out->Write("half written");
            raise(signal);
            _exit(3);
        }
        int status = 0;
        ASSERT_EQ(waitpid(pid, &status, 0), pid);
        ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
        EXPECT_EQ(WTERMSIG(status), signal);
        EXPECT_TRUE(testing::TempFilesIn(dir).empty()) << testing::TempFilesIn(dir).front();
        EXPECT_EQ(Slurp(dir + "/out.txt"), "previous");
        EXPECT_FALSE(fs::exists(dir + "/other.txt"));
    }
}

TEST(OutputFile, AbandonedOutputKeepsThePreviousFile) {
    const std::string dir = testing::ScratchDir("output_abandon");
    std::ofstream(dir + "/result.csv") << "good old data\n";
    {
        auto out = OutputFile::Create(dir + "/result.csv");
        ASSERT_TRUE(out);
        out->Write("half a new fi");
        // Destroyed without Commit(): a failed run.
    }
    EXPECT_EQ(Slurp(dir + "/result.csv"), "good old data\n");
    EXPECT_EQ(CountEntries(dir), 1);
}

TEST(OutputFile, RefusesToOverwriteAnInput) {
    const std::string dir = testing::ScratchDir("output_input");
    std::ofstream(dir + "/clip.amc") << "1\n";
    const std::string inputs[] = {dir + "/clip.amc"};
    auto out = OutputFile::Create(dir + "/./clip.amc", inputs);
    ASSERT_FALSE(out);
    EXPECT_EQ(out.error().kind(), ErrorKind::kOutput);
    EXPECT_NE(out.error().message().find("same file as the input"), std::string::npos);
    EXPECT_EQ(Slurp(dir + "/clip.amc"), "1\n");
}

TEST(OutputFile, MissingDirectoryIsAnError) {
    const std::string dir = testing::ScratchDir("output_missing_dir");
    auto out = OutputFile::Create(dir + "/no/such/dir/out.csv");
    ASSERT_FALSE(out);
    EXPECT_NE(out.error().message().find("does not exist"), std::string::npos);
}

// --- Special outputs, long names (issue #18) ----------------------------------------------

TEST(TempPathBeside, FitsNameMaxForALegalLongName) {
    const std::string dir = testing::ScratchDir("temp_long_name");
    for (const std::size_t length :
         {std::size_t{1}, std::size_t{200}, std::size_t{250}, std::size_t{255}}) {
        const std::string name(length, 'n');
        const std::string a = TempPathBeside(dir + "/" + name, ".png");
        const std::string b = TempPathBeside(dir + "/" + name, ".png");
        EXPECT_NE(a, b);  // unique: the pid and counter are kept whole
        const std::string file = fs::path(a).filename().string();
        EXPECT_LE(file.size(), 255u) << length;
        EXPECT_TRUE(file.starts_with(".n")) << file;
        EXPECT_TRUE(file.ends_with(".png")) << file;
        EXPECT_NE(file.find(".tmp-"), std::string::npos);
        EXPECT_EQ(fs::path(a).parent_path(), fs::path(dir));
    }
    // A 255-byte output name is written and committed.
    const std::string target = dir + "/" + std::string(251, 'x') + ".csv";
    auto out = OutputFile::Create(target);
    ASSERT_TRUE(out) << out.error().ToString();
    out->Write("long\n");
    ASSERT_TRUE(out->Commit());
    EXPECT_EQ(Slurp(target), "long\n");
    // 256 bytes is refused up front.
    auto too_long = OutputFile::Create(dir + "/" + std::string(252, 'x') + ".csv");
    ASSERT_FALSE(too_long);
    EXPECT_NE(too_long.error().message().find("File name too long"), std::string::npos);
}

TEST(ResolveOutput, KindsOfTarget) {
    const std::string dir = testing::ScratchDir("resolve_output");
    {
        auto t = ResolveOutput("-");
        ASSERT_TRUE(t);
        EXPECT_EQ(t->kind, OutputTarget::Kind::kStdout);
    }
    {
        auto t = ResolveOutput(dir + "/new.csv");
        ASSERT_TRUE(t);
        EXPECT_EQ(t->kind, OutputTarget::Kind::kFile);
        EXPECT_FALSE(t->replaces);
    }
    {
        // Stat only: nothing is written to /dev/null here.
        auto t = ResolveOutput("/dev/null");
        ASSERT_TRUE(t);
        EXPECT_EQ(t->kind, OutputTarget::Kind::kStream);
        ASSERT_EQ(mkfifo((dir + "/fifo").c_str(), 0600), 0);
        auto f = ResolveOutput(dir + "/fifo");
        ASSERT_TRUE(f);
        EXPECT_EQ(f->kind, OutputTarget::Kind::kStream);
    }
    {
        std::ofstream(dir + "/real.csv") << "old\n";
        chmod((dir + "/real.csv").c_str(), 0640);
        fs::create_symlink("real.csv", dir + "/link.csv");
        auto t = ResolveOutput(dir + "/link.csv");
        ASSERT_TRUE(t);
        EXPECT_EQ(t->kind, OutputTarget::Kind::kFile);
        EXPECT_TRUE(t->replaces);
        EXPECT_EQ(t->mode, 0640u);
        EXPECT_EQ(fs::path(t->file), fs::canonical(dir + "/real.csv"));
    }
    {
        fs::create_symlink("nowhere.csv", dir + "/dangling.csv");
        auto t = ResolveOutput(dir + "/dangling.csv");
        ASSERT_FALSE(t);
        EXPECT_EQ(t.error().kind(), ErrorKind::kOutput);
        EXPECT_NE(t.error().message().find("dangling symbolic link"), std::string::npos);
    }
}

TEST(OutputFile, SymlinkToAFileReplacesTheFileAndKeepsTheLink) {
    const std::string dir = testing::ScratchDir("output_symlink");
    std::ofstream(dir + "/real.csv") << "old\n";
    chmod((dir + "/real.csv").c_str(), 0600);
    fs::create_symlink("real.csv", dir + "/link.csv");
    auto out = OutputFile::Create(dir + "/link.csv");
    ASSERT_TRUE(out);
    out->Write("new\n");
    ASSERT_TRUE(out->Commit());
    EXPECT_TRUE(fs::is_symlink(dir + "/link.csv"));
    EXPECT_EQ(Slurp(dir + "/real.csv"), "new\n");
    EXPECT_EQ(fs::status(dir + "/real.csv").permissions(),
              fs::perms::owner_read | fs::perms::owner_write);  // the replaced file's mode
    EXPECT_EQ(CountEntries(dir), 2);
}

TEST(OutputFile, WritesIntoAFifoAndReportsAFullDevice) {
    const std::string dir = testing::ScratchDir("output_fifo");
    const std::string fifo = dir + "/pipe";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    std::string received;
    std::thread reader([&] { received = Slurp(fifo); });
    {
        auto out = OutputFile::Create(fifo);
        ASSERT_TRUE(out) << out.error().ToString();
        out->Write("through the pipe\n");
        ASSERT_TRUE(out->Commit());
    }
    reader.join();
    EXPECT_EQ(received, "through the pipe\n");
    struct stat st {};
    ASSERT_EQ(stat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));  // still a FIFO, never replaced
    EXPECT_EQ(CountEntries(dir), 1);

    // /dev/full is written straight into (never replaced); ENOSPC is an output error.
    auto full = OutputFile::Create("/dev/full");
    ASSERT_TRUE(full);
    full->Write(std::string(1 << 16, 'x'));
    auto committed = full->Commit();
    ASSERT_FALSE(committed);
    EXPECT_EQ(committed.error().kind(), ErrorKind::kOutput);
    EXPECT_NE(committed.error().message().find("No space left on device"), std::string::npos);
}

TEST(OutputFile, ReaderGoingAwayIsAnErrorNotSigpipe) {
    const std::string dir = testing::ScratchDir("output_epipe");
    const std::string fifo = dir + "/pipe";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    std::thread reader([&] {
        const int fd = open(fifo.c_str(), O_RDONLY);
        char byte;
        (void)read(fd, &byte, 1);
        close(fd);
    });
    auto out = OutputFile::Create(fifo);
    ASSERT_TRUE(out);
    for (int i = 0; i < 64; ++i) out->Write(std::string(1 << 16, 'x'));  // more than a pipe holds
    auto committed = out->Commit();
    reader.join();
    ASSERT_FALSE(committed);  // and the test process is still alive
    EXPECT_NE(committed.error().message().find("Broken pipe"), std::string::npos);
}

TEST(CommitStaged, CopiesIntoAFifoAndRemovesTheTemporary) {
    const std::string dir = testing::ScratchDir("commit_staged_fifo");
    const std::string fifo = dir + "/pipe.png";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    auto target = ResolveOutput(fifo);
    ASSERT_TRUE(target);
    const std::string temp = StagingPath(*target, ".png");
    EXPECT_NE(fs::path(temp).parent_path(), fs::path(dir));  // not beside a FIFO: in $TMPDIR
    std::ofstream(temp) << "image bytes";
    std::string received;
    std::thread reader([&] { received = Slurp(fifo); });
    ASSERT_TRUE(CommitStaged(temp, *target));
    reader.join();
    EXPECT_EQ(received, "image bytes");
    EXPECT_FALSE(fs::exists(temp));
}

// --- Permission denied (EACCES) ------------------------------------------------------------
//
// Root may read and write anything, so as root (as in CI) the checks run in a forked child that
// has dropped to this throwaway uid and gid (nobody), with no supplementary groups.
constexpr uid_t kUnprivilegedId = 65534;

// A folder for the permission checks, reachable by every uid (the build tree may sit under a
// folder the unprivileged uid cannot enter, such as /root): DIR/readable.txt (0644),
// DIR/secret.txt (0000), DIR/closed/ (0000, holding inside.txt), DIR/ro/ (0555) and DIR/rw/ (owned
// by the user who runs the checks). `ready` is false when it could not be made. Removed by the
// destructor.
struct PermissionFolder {
    std::string dir;
    bool ready = false;

    explicit PermissionFolder(uid_t runner) {
        std::string pattern = (fs::temp_directory_path() / "mocap_eacces_XXXXXX").string();
        if (!mkdtemp(pattern.data())) return;
        dir = pattern;
        chmod(dir.c_str(), 0755);
        std::ofstream(dir + "/readable.txt") << "hello\n";
        std::ofstream(dir + "/secret.txt") << "secret\n";
        chmod((dir + "/secret.txt").c_str(), 0);
        fs::create_directory(dir + "/closed");
        std::ofstream(dir + "/closed/inside.txt") << "inside\n";
        chmod((dir + "/closed").c_str(), 0);
        fs::create_directory(dir + "/ro");
        chmod((dir + "/ro").c_str(), 0555);
        fs::create_directory(dir + "/rw");
        ready = runner == geteuid() || chown((dir + "/rw").c_str(), runner, runner) == 0;
    }
    ~PermissionFolder() {
        if (dir.empty()) return;
        chmod((dir + "/closed").c_str(), 0755);
        chmod((dir + "/ro").c_str(), 0755);
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

// The checks, as plain code (no gtest: they may run in a forked child): each failure described,
// none when our file I/O reports every EACCES as "Permission denied", naming the file and the
// folder, and still reads and writes where it may.
std::vector<std::string> CheckPermissionDenied(const std::string& dir) {
    std::vector<std::string> failures;
    const auto expect_error = [&](const std::string& what, const Expected<void>& result,
                                  ErrorKind kind, const std::string& text) {
        if (result) {
            failures.push_back(what + ": succeeded (expected '" + text + "')");
        } else if (result.error().kind() != kind || result.error().ToString() != text) {
            failures.push_back(what + ": '" + result.error().ToString() + "' (expected '" + text +
                               "')");
        }
    };
    const auto read_file = [](const std::string& path) -> Expected<void> {
        MOCAP_TRY(ReadTextFile(path));
        return {};
    };
    const auto write_file = [](const std::string& path) -> Expected<void> {
        MOCAP_ASSIGN_OR_RETURN(OutputFile out, OutputFile::Create(path));
        out.Write("data\n");
        return out.Commit();
    };
    // The controls: the folder is reachable, so what follows is about each file's own mode.
    if (auto ok = read_file(dir + "/readable.txt"); !ok) {
        failures.push_back("readable.txt: " + ok.error().ToString());
    }
    if (auto ok = write_file(dir + "/rw/out.csv"); !ok) {
        failures.push_back("rw/out.csv: " + ok.error().ToString());
    }
    expect_error("an unreadable file", read_file(dir + "/secret.txt"), ErrorKind::kInput,
                 dir + "/secret.txt: cannot open: Permission denied");
    expect_error("a file in a closed folder", read_file(dir + "/closed/inside.txt"),
                 ErrorKind::kInput, dir + "/closed/inside.txt: cannot open: Permission denied");
    expect_error("an output in a read-only folder", write_file(dir + "/ro/out.csv"),
                 ErrorKind::kOutput,
                 dir + "/ro/out.csv: cannot create a file in '" + dir + "/ro': Permission denied");
    expect_error(
        "an output in a closed folder", write_file(dir + "/closed/out.csv"), ErrorKind::kOutput,
        dir + "/closed/out.csv: cannot create a file in '" + dir + "/closed': Permission denied");
    struct stat st {};
    if (stat((dir + "/ro/out.csv").c_str(), &st) == 0) failures.push_back("ro/out.csv exists");
    return failures;
}

// Runs CheckPermissionDenied(dir) in a child that drops to kUnprivilegedId; its exit status says
// how it went (0 passed, 1 failed, 2 could not drop), the failures come back through a pipe.
struct ChildResult {
    int status = -1;
    std::string failures;
};

ChildResult CheckInUnprivilegedChild(const std::string& dir) {
    int fds[2];
    if (pipe(fds) != 0) return {};
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid < 0) return {};
    if (pid == 0) {
        close(fds[0]);
        const bool dropped = setgroups(0, nullptr) == 0 &&
                             setresgid(kUnprivilegedId, kUnprivilegedId, kUnprivilegedId) == 0 &&
                             setresuid(kUnprivilegedId, kUnprivilegedId, kUnprivilegedId) == 0 &&
                             setresuid(0, 0, 0) != 0;  // and no way back
        if (!dropped) _exit(2);
        std::string text;
        for (const std::string& f : CheckPermissionDenied(dir)) text += f + "\n";
        for (std::size_t done = 0; done < text.size();) {
            const ssize_t n = write(fds[1], text.data() + done, text.size() - done);
            if (n <= 0) break;
            done += static_cast<std::size_t>(n);
        }
        _exit(text.empty() ? 0 : 1);
    }
    close(fds[1]);
    ChildResult result;
    char buffer[4096];
    for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) {
        result.failures.append(buffer, static_cast<std::size_t>(n));
    }
    close(fds[0]);
    int status = 0;
    if (waitpid(pid, &status, 0) == pid && WIFEXITED(status)) result.status = WEXITSTATUS(status);
    return result;
}

TEST(FileIo, PermissionDeniedIsAClearError) {
    const bool root = geteuid() == 0;
    const PermissionFolder folder(root ? kUnprivilegedId : geteuid());
    ASSERT_TRUE(folder.ready) << "cannot make the permission folder under "
                              << fs::temp_directory_path();
    if (!root) {
        const std::vector<std::string> failures = CheckPermissionDenied(folder.dir);
        for (const std::string& f : failures) ADD_FAILURE() << f;
        return;
    }
    const ChildResult child = CheckInUnprivilegedChild(folder.dir);
    if (child.status == 2) {
        GTEST_SKIP() << "running as root, and cannot drop to uid " << kUnprivilegedId
                     << " (setgroups/setresgid/setresuid refused)";
    }
    EXPECT_EQ(child.status, 0) << "the unprivileged child (uid " << kUnprivilegedId << ") failed:\n"
                               << child.failures;
}

// TempFileProcess reads back exactly the names TempPathBeside makes, and nothing else.
TEST(TempFileProcess, ReadsBackTheNamesTempPathBesideMakes) {
    const std::string made =
        std::filesystem::path(TempPathBeside("/out/run.mkv", ".mkv")).filename().string();
    EXPECT_EQ(TempFileProcess(made, "/out/run.mkv"), static_cast<long>(getpid()));
    EXPECT_EQ(TempFileProcess(".run.mkv.tmp-12-3", "/out/run.mkv"), 12);
    EXPECT_EQ(TempFileProcess(".run.mkv.tmp-12-3.png", "run.mkv"), 12);
    for (const char* other : {".run.mkv.tmp-backup", ".run.mkv.tmp-12", ".run.mkv.tmp-12-",
                              ".run.mkv.tmp-12-3x", ".walk.mkv.tmp-12-3", "run.mkv.tmp-12-3"}) {
        EXPECT_FALSE(TempFileProcess(other, "/out/run.mkv")) << other;
    }
}

}  // namespace
}  // namespace mocap::core
