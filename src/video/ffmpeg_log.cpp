// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "video/ffmpeg_log.h"

#include <fmt/format.h>

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <mutex>

#include "video/muxer.h"

extern "C" {
#include <libavutil/log.h>
}

namespace mocap::video {
namespace {

std::mutex g_mutex;
std::string g_last;  // guarded by g_mutex
std::atomic<bool> g_verbose{false};

void LogCallback(void* object, int level, const char* format, va_list args) {
    if (level > AV_LOG_WARNING) {
        if (g_verbose.load() && level <= AV_LOG_INFO)
            av_log_default_callback(object, level, format, args);
        return;
    }
    char line[1024];
    int prefix = 1;
    av_log_format_line2(object, level, format, args, line, sizeof line, &prefix);
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    if (text.empty()) return;
    if (g_verbose.load()) std::fprintf(stderr, "%s\n", text.c_str());
    std::lock_guard lock(g_mutex);
    g_last = std::move(text);
}

}  // namespace

void ConfigureFfmpegLog(bool verbose) {
    g_verbose.store(verbose);
    av_log_set_level(verbose ? AV_LOG_INFO : AV_LOG_WARNING);
    av_log_set_callback(LogCallback);
}

std::string TakeLastFfmpegMessage() {
    std::lock_guard lock(g_mutex);
    std::string last;
    last.swap(g_last);
    return last;
}

core::Error FfmpegError(core::ErrorKind kind, const std::string& path, const std::string& what,
                        int code) {
    std::string text = code ? fmt::format("{}: {}", what, AvErrorText(code)) : what;
    if (const std::string logged = TakeLastFfmpegMessage(); !logged.empty()) {
        text += fmt::format(" ({})", logged);
    }
    return core::Error(kind, core::FileLoc{path, 0, 0}, std::move(text));
}

}  // namespace mocap::video
