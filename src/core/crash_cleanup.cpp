// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/crash_cleanup.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <mutex>

namespace mocap::core {
namespace {

constexpr int kMaxDirs = 32;
constexpr std::size_t kMaxDirBytes = 4096;

// Folders noted so far: slots [0, g_dir_count) are complete (written before the count grows).
char g_dirs[kMaxDirs][kMaxDirBytes];
std::atomic<int> g_dir_count{0};
std::mutex g_dirs_mutex;  // writers only; the handler reads the published slots
char g_marker[32];        // ".tmp-PID-", made at install time
std::atomic<bool> g_installed{false};

bool HasMarker(const char* name) { return name[0] == '.' && std::strstr(name, g_marker); }

// Unlinks this process's temporary files in `dir`. Async-signal-safe.
void RemoveTempFilesIn(const char* dir) {
    const int fd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    alignas(dirent64) char buffer[8192];
    for (;;) {
        const ssize_t n = getdents64(fd, buffer, sizeof(buffer));
        if (n <= 0) break;
        for (ssize_t at = 0; at < n;) {
            const auto* entry = reinterpret_cast<const dirent64*>(buffer + at);
            if (HasMarker(entry->d_name)) (void)unlinkat(fd, entry->d_name, 0);
            at += entry->d_reclen;
        }
    }
    ::close(fd);
}

void OnCrash(int signal) {
    const int count = g_dir_count.load(std::memory_order_acquire);
    for (int i = 0; i < count; ++i) RemoveTempFilesIn(g_dirs[i]);
    // SA_RESETHAND restored the default action; SA_NODEFER lets this raise take effect now.
    raise(signal);
}

constexpr bool kUnderAddressSanitizer =
#if defined(__SANITIZE_ADDRESS__)
    true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    true;
#else
    false;
#endif
#else
    false;
#endif

}  // namespace

void InstallCrashCleanup() {
    if (kUnderAddressSanitizer || g_installed.exchange(true)) return;
    std::snprintf(g_marker, sizeof(g_marker), ".tmp-%ld-", static_cast<long>(getpid()));
    // An alternate stack, so a stack overflow can still be handled.
    static char alt_stack[64 * 1024];
    stack_t ss{};
    ss.ss_sp = alt_stack;
    ss.ss_size = sizeof(alt_stack);
    (void)sigaltstack(&ss, nullptr);
    struct sigaction action {};
    action.sa_handler = OnCrash;
    action.sa_flags = SA_RESETHAND | SA_NODEFER | SA_ONSTACK;
    sigemptyset(&action.sa_mask);
    for (int s : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) (void)sigaction(s, &action, nullptr);
}

void NoteTempDirectory(const std::string& dir) {
    if (dir.size() >= kMaxDirBytes) return;
    std::lock_guard<std::mutex> lock(g_dirs_mutex);
    const int count = g_dir_count.load(std::memory_order_relaxed);
    for (int i = 0; i < count; ++i) {
        if (dir == g_dirs[i]) return;
    }
    if (count == kMaxDirs) return;
    std::memcpy(g_dirs[count], dir.c_str(), dir.size() + 1);
    g_dir_count.store(count + 1, std::memory_order_release);
}

}  // namespace mocap::core
