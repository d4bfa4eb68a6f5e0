// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "batch/clip_record.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <system_error>

#include "core/check.h"
#include "core/file_io.h"

extern "C" {
#include <libavutil/mem.h>
#include <libavutil/sha.h>
}

namespace mocap::batch {
namespace fs = std::filesystem;
namespace {

constexpr int kRecordFormat = 1;  // the sidecar's layout version
constexpr std::uint64_t kMaxRecordBytes = 1 << 24;

// SHA-256 through libavutil.
class Sha256 {
  public:
    Sha256() : sha_(av_sha_alloc()) {
        CHECK(sha_ != nullptr);
        av_sha_init(sha_.get(), 256);
    }
    void Add(std::string_view bytes) {
        av_sha_update(sha_.get(), reinterpret_cast<const std::uint8_t*>(bytes.data()),
                      bytes.size());
    }
    // A field: its length, then its bytes (so that no two sequences of fields hash alike).
    void AddField(std::string_view bytes) {
        Add(fmt::format("{}:", bytes.size()));
        Add(bytes);
    }
    std::string HexDigest() {
        std::uint8_t digest[32];
        av_sha_final(sha_.get(), digest);
        std::string hex;
        for (std::uint8_t byte : digest) hex += fmt::format("{:02x}", byte);
        return hex;
    }

  private:
    struct Free {
        void operator()(AVSHA* sha) const { av_free(sha); }
    };
    std::unique_ptr<AVSHA, Free> sha_;
};

// Adds a text input (a skeleton, a motion), read as its parser will read it: a FIFO, a device
// or a file over the size limit is the parser's own error, at once.
core::Expected<void> AddText(const std::string& path, Sha256* sha) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path));
    sha->AddField(text);
    return {};
}

// Adds the bytes of the image at `path`, or of each file in the folder (a cubemap's faces),
// stopping when a signal comes.
core::Expected<void> AddImage(const std::string& path, Sha256* sha) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        std::vector<fs::path> files;
        for (const fs::directory_entry& e : fs::directory_iterator(path, ec)) {
            if (e.is_regular_file(ec)) files.push_back(e.path());
        }
        std::sort(files.begin(), files.end());
        for (const fs::path& f : files) {
            sha->AddField(f.filename().string());
            MOCAP_TRY(AddImage(f.string(), sha));
        }
        return {};
    }
    MOCAP_TRY(core::CheckInputFile(path, "an image file or a folder of cubemap faces"));
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                         std::fclose);
    if (!file) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot read: {}", std::strerror(errno)));
    }
    std::vector<char> buffer(1 << 20);
    Sha256 content;
    while (const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get())) {
        if (core::PendingInterrupt()) {
            return core::Error(core::ErrorKind::kInterrupted, core::FileLoc{path, 0, 0},
                               "interrupted while reading it");
        }
        content.Add(std::string_view(buffer.data(), n));
    }
    if (std::ferror(file.get())) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0}, "read error");
    }
    sha->AddField(content.HexDigest());
    return {};
}

std::string Folder(const std::string& path) {
    return fs::absolute(path).parent_path().lexically_normal().string();
}

// `path` relative to `folder` (the record's), and back.
std::string RelativeTo(const std::string& path, const std::string& folder) {
    return fs::absolute(path).lexically_normal().lexically_relative(folder).string();
}

nlohmann::json FactsJson(const ClipFacts& f) {
    return {{"frames", f.frames},
            {"first_frame", f.first_frame},
            {"fps", f.fps},
            {"width", f.width},
            {"height", f.height},
            {"duration_s", f.duration_s},
            {"source_seconds", f.source_seconds},
            {"source", f.source},
            {"warp", f.warp},
            {"render_seconds", f.render_seconds}};
}

ClipFacts FactsOf(const nlohmann::json& j) {
    ClipFacts f;
    f.frames = j.at("frames").get<int>();
    f.first_frame = j.at("first_frame").get<int>();
    f.fps = j.at("fps").get<double>();
    f.width = j.at("width").get<int>();
    f.height = j.at("height").get<int>();
    f.duration_s = j.at("duration_s").get<double>();
    f.source_seconds = j.at("source_seconds").get<double>();
    f.source = j.at("source").get<std::string>();
    f.warp = j.at("warp").get<std::string>();
    f.render_seconds = j.at("render_seconds").get<double>();
    return f;
}

// The process `pid` is running on this machine (or may be: not ours to signal).
bool Running(long pid) {
    return pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
}

// Removes the temporary files of `files` (".NAME.tmp-PID-N[.EXT]", core/file_io.h) whose
// process is gone: regular files of exactly that form, nothing else. Each folder is listed once.
void RemoveStaleTemporaries(const std::vector<std::string>& files) {
    std::map<fs::path, std::vector<const std::string*>> by_folder;
    for (const std::string& file : files) {
        const fs::path target(file);
        by_folder[target.has_parent_path() ? target.parent_path() : fs::path(".")].push_back(&file);
    }
    for (const auto& [dir, targets] : by_folder) {
        std::error_code ec;
        for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
            const std::string name = e.path().filename().string();
            for (const std::string* target : targets) {
                const auto pid = core::TempFileProcess(name, *target);
                if (pid && !Running(*pid) && fs::is_regular_file(e.symlink_status(ec))) {
                    fs::remove(e.path(), ec);
                }
            }
        }
    }
}

}  // namespace

std::string RecordPath(const std::string& output) { return output + ".batch.json"; }

core::Expected<std::string> Fingerprint(const spec::RenderSpec& spec, std::string_view asked) {
    Sha256 sha;
    sha.AddField(fmt::format("mocap-render {} batch record {}", MOCAP_VERSION, kRecordFormat));
    sha.AddField(asked);
    for (const spec::ActorSpec& actor : spec.actors) {
        MOCAP_TRY(AddText(actor.skeleton_path, &sha));
        if (!actor.motion_path.empty()) MOCAP_TRY(AddText(actor.motion_path, &sha));
    }
    for (const std::string* image : {&spec.sky.image, &spec.floor.image}) {
        sha.AddField(image->empty() ? "no image" : "image");
        if (!image->empty()) MOCAP_TRY(AddImage(*image, &sha));
    }
    return sha.HexDigest();
}

std::optional<ClipRecord> CompleteRecord(const std::string& output, std::string_view fingerprint) {
    auto text = core::ReadTextFile(RecordPath(output), kMaxRecordBytes);
    if (!text) return std::nullopt;
    try {
        const nlohmann::json j = nlohmann::json::parse(*text);
        if (j.at("format").get<int>() != kRecordFormat) return std::nullopt;
        ClipRecord record;
        record.fingerprint = j.at("fingerprint").get<std::string>();
        if (record.fingerprint != fingerprint) return std::nullopt;
        const std::string folder = Folder(output);
        for (const nlohmann::json& file : j.at("outputs")) {
            const std::string path =
                (fs::path(folder) / file.at("path").get<std::string>()).string();
            std::error_code ec;
            const std::uintmax_t size = fs::file_size(path, ec);
            if (ec || size != file.at("bytes").get<std::uint64_t>()) return std::nullopt;
            record.outputs.push_back(path);
        }
        record.facts = FactsOf(j.at("facts"));
        return record;
    } catch (const nlohmann::json::exception&) {
        return std::nullopt;  // not a record of ours (or an older one): redo the clip
    }
}

core::Expected<void> CheckRecordPath(const std::string& output,
                                     std::span<const std::string> inputs) {
    const std::string path = RecordPath(output);
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(path, ec);
    if (fs::exists(status) && !fs::is_regular_file(status)) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{path, 0, 0},
                           "is not a regular file (expected this batch's record of the clip, or "
                           "nothing: remove it)");
    }
    return core::CheckOutputPath(path, inputs);
}

core::Expected<void> WriteRecord(const std::string& output, const ClipRecord& record) {
    MOCAP_TRY(CheckRecordPath(output, {}));
    const std::string folder = Folder(output);
    nlohmann::json outputs = nlohmann::json::array();
    for (const std::string& path : record.outputs) {
        std::error_code ec;
        const std::uintmax_t size = fs::file_size(path, ec);
        if (ec) {
            return core::Error(core::ErrorKind::kOutput, core::FileLoc{path, 0, 0},
                               fmt::format("written but now missing: {}", ec.message()));
        }
        outputs.push_back({{"path", RelativeTo(path, folder)}, {"bytes", size}});
    }
    const nlohmann::json j = {{"format", kRecordFormat},
                              {"tool", fmt::format("mocap-render {}", MOCAP_VERSION)},
                              {"fingerprint", record.fingerprint},
                              {"outputs", outputs},
                              {"facts", FactsJson(record.facts)}};
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile file, core::OutputFile::Create(RecordPath(output)));
    file.Write(j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
    return file.Commit();
}

void ForgetClip(const std::string& output, const std::vector<std::string>& files) {
    std::error_code ec;
    if (fs::is_regular_file(fs::symlink_status(RecordPath(output), ec))) {
        fs::remove(RecordPath(output), ec);
    }
    RemoveStaleTemporaries(files);
}

}  // namespace mocap::batch
