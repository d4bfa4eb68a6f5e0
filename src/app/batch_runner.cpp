// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "app/batch_runner.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "app/commands.h"
#include "app/render_sinks.h"
#include "batch/clip_record.h"
#include "io/image_file.h"
#include "video/concat.h"
#include "video/ffmpeg_log.h"
#include "video/muxer.h"

namespace mocap::app {
namespace fs = std::filesystem;

std::string_view StatusName(ClipResult::Status status) {
    switch (status) {
        case ClipResult::Status::kRendered:
            return "rendered";
        case ClipResult::Status::kSkipped:
            return "skipped";
        case ClipResult::Status::kPart:
            return "empty part";
        case ClipResult::Status::kFailed:
            break;
    }
    return "failed";
}

namespace {

// A contact sheet's layout beside each video, and its tiles' size against the video's.
constexpr std::pair<int, int> kSheetLayout = {4, 3};
constexpr int kSheetTileDivisor = 4;
// ... but tiles at least this wide (or the video's width), so that their captions fit.
constexpr int kMinSheetTileWidth = 320;

std::string PartPath(const std::string& output, const spec::Chunk& part) {
    return fmt::format("{}.parts/{}-of-{}{}", output, part.index, part.count,
                       fs::path(output).extension().string());
}

std::string SourceName(const spec::ActorSpec& actor) {
    const std::string skeleton = fs::path(actor.skeleton_path).filename().string();
    if (actor.motion_path.empty()) return skeleton;
    return fmt::format("{} + {}", skeleton, fs::path(actor.motion_path).filename().string());
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A clip (or part) whose record says it is complete.
void Skipped(const batch::ClipRecord& record, ClipResult* result) {
    result->status = ClipResult::Status::kSkipped;
    result->facts = record.facts;
    result->outputs = record.outputs;
}

std::uint64_t SizeOf(const std::vector<std::string>& files) {
    std::uint64_t bytes = 0;
    for (const std::string& f : files) {
        std::error_code ec;
        const auto size = fs::file_size(f, ec);
        if (!ec) bytes += size;
    }
    return bytes;
}

}  // namespace

core::Expected<void> MakeFolder(const std::string& dir) {
    if (dir.empty()) return {};
    // Another process (a chunk of the same clip on another node) may make it at the same time:
    // that is success, as long as a folder is there afterwards.
    std::error_code ec;
    fs::create_directories(dir, ec);
    std::error_code status_ec;
    if (fs::is_directory(dir, status_ec)) return {};
    if (fs::exists(fs::symlink_status(dir, status_ec))) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir, 0, 0},
                           "is not a folder (expected the folder the outputs go to)");
    }
    return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir, 0, 0},
                       fmt::format("cannot make the folder: {}", ec.message()));
}

// The clips of one run, on the GL context they share.
class BatchRunner::Impl {
  public:
    explicit Impl(const BatchMode& mode) : chunk_(mode.chunk), join_(mode.join) {}

    ClipResult Process(batch::BatchClip& clip) {
        const auto start = std::chrono::steady_clock::now();
        ClipResult result;
        auto done = clip.error ? core::Expected<void>(*clip.error) : Dispatch(clip, &result);
        if (!done) {
            result.status = ClipResult::Status::kFailed;
            result.error = done.error().ToString();
        }
        result.bytes = SizeOf(result.outputs);
        result.seconds = SecondsSince(start);
        return result;
    }

  private:
    core::Expected<void> Dispatch(batch::BatchClip& clip, ClipResult* result) {
        spec::RenderSpec& spec = clip.spec;
        MOCAP_ASSIGN_OR_RETURN(const std::string fingerprint, batch::Fingerprint(spec, clip.asked));
        const bool video = video::IsVideoPath(spec.output.path);
        if (auto record = batch::CompleteRecord(spec.output.path, fingerprint)) {
            // Done (a requeued part of a joined clip too): what its parts left goes.
            if (chunk_ || join_ > 0) RemoveParts(spec.output.path);
            Skipped(*record, result);
            return {};
        }
        MOCAP_TRY(MakeFolder(fs::path(spec.output.path).parent_path().string()));
        MOCAP_TRY(CheckClipFiles(spec));
        if (chunk_ && video) return RenderPart(clip, fingerprint, result);
        if (chunk_ && chunk_->index != 1) {
            result->status = ClipResult::Status::kPart;  // part 1 renders it whole
            return {};
        }
        if (join_ > 0 && video) return JoinParts(clip, fingerprint, result);
        if (join_ > 0) {
            return core::Error(core::ErrorKind::kInput, core::FileLoc{spec.output.path, 0, 0},
                               "not rendered: part 1 of a chunked batch renders it whole "
                               "(run batch --chunk 1/N first)");
        }
        return RenderWhole(clip, fingerprint, result);
    }

    // Before anything is rendered: every file the clip writes can be written (a name the system
    // takes, not an input, the record not a link or special file), so that a clip fails whole.
    static core::Expected<void> CheckClipFiles(const spec::RenderSpec& spec) {
        const std::vector<std::string> inputs = RenderInputs(spec);
        for (const std::string& file : batch::ClipFiles(spec)) {
            const std::size_t length = fs::path(file).filename().string().size();
            if (length > NAME_MAX) {
                return core::Error(
                    core::ErrorKind::kOutput, core::FileLoc{spec.output.path, 0, 0},
                    fmt::format("the name of '{}' is {} bytes, over the {} a file name may have "
                                "(a clip's poster, sheet and record add up to 15 bytes to its "
                                "output's name)",
                                fs::path(file).filename().string(), length, NAME_MAX));
            }
        }
        MOCAP_TRY(batch::CheckRecordPath(spec.output.path, inputs));
        if (!video::IsVideoPath(spec.output.path)) return {};
        for (const std::string& image :
             {batch::PosterPath(spec.output.path), batch::SheetPath(spec.output.path)}) {
            MOCAP_TRY(core::CheckOutputPath(image, inputs));
        }
        return {};
    }

    static void RemoveParts(const std::string& output) {
        std::error_code ec;
        const std::string parts = output + ".parts";
        if (fs::is_directory(fs::symlink_status(parts, ec))) fs::remove_all(parts, ec);
    }

    // After a clip failed half way (its poster could not be written, a full disk): the files
    // this run put in place go too, so that nothing is left under the clip's names.
    static void Discard(const std::vector<std::string>& written) {
        for (const std::string& file : written) {
            std::error_code ec;
            if (fs::is_regular_file(fs::symlink_status(file, ec))) fs::remove(file, ec);
        }
    }

    core::Expected<void> RenderWhole(batch::BatchClip& clip, const std::string& fingerprint,
                                     ClipResult* result) {
        const spec::RenderSpec& spec = clip.spec;
        batch::ForgetClip(spec.output.path, batch::ClipFiles(spec));
        const auto start = std::chrono::steady_clock::now();
        // The render prints no lines of its own (the batch prints one per clip), but its
        // warnings (a truncated AMC, an implausible height) unless -q: a preview of a database
        // is where a damaged clip should be seen.
        MOCAP_ASSIGN_OR_RETURN(const RenderOutcome outcome,
                               RenderWith(&resources_, spec, clip.given, nullptr, nullptr));
        batch::ClipFacts facts = FactsOf(spec, outcome);
        std::vector<std::string> outputs = video::IsVideoPath(spec.output.path)
                                               ? std::vector<std::string>{spec.output.path}
                                               : WrittenImages(spec, outcome);
        auto finished = video::IsVideoPath(spec.output.path)
                            ? RenderPosterAndSheet(clip, facts, &outputs)
                            : core::Expected<void>();
        facts.render_seconds = SecondsSince(start);
        if (finished) finished = Finish(spec.output.path, fingerprint, facts, outputs, result);
        if (!finished) Discard(outputs);
        return finished;
    }

    // The frame files an image-sequence render wrote (one file for a still).
    static std::vector<std::string> WrittenImages(const spec::RenderSpec& spec,
                                                  const RenderOutcome& outcome) {
        auto pattern = io::FramePattern::Parse(spec.output.path);
        if (!pattern || !pattern->has_pattern()) return {spec.output.path};
        std::vector<std::string> files;
        for (int k = outcome.first_frame; k < outcome.first_frame + outcome.frames; ++k) {
            files.push_back(pattern->Path(k));
        }
        return files;
    }

    core::Expected<void> Finish(const std::string& output, const std::string& fingerprint,
                                const batch::ClipFacts& facts, std::vector<std::string> outputs,
                                ClipResult* result) {
        MOCAP_TRY(batch::WriteRecord(output, {fingerprint, outputs, facts}));
        result->status = ClipResult::Status::kRendered;
        result->facts = facts;
        result->outputs = std::move(outputs);
        return {};
    }

    static batch::ClipFacts FactsOf(const spec::RenderSpec& spec, const RenderOutcome& outcome) {
        batch::ClipFacts facts;
        facts.frames = outcome.frames;
        facts.first_frame = outcome.first_frame;
        facts.fps = outcome.fps;
        facts.width = spec.output.width;
        facts.height = spec.output.height;
        facts.duration_s = outcome.frames / outcome.fps;
        facts.source_seconds = outcome.source_seconds;
        facts.source = SourceName(spec.actors.front());
        facts.warp = outcome.warp;
        return facts;
    }

    // The poster (the middle frame) and the contact sheet of the frames the video holds.
    core::Expected<void> RenderPosterAndSheet(const batch::BatchClip& clip,
                                              const batch::ClipFacts& facts,
                                              std::vector<std::string>* outputs) {
        spec::RenderSpec poster = clip.spec;
        poster.actors.front().load.quiet = true;  // the video's render warned already
        poster.output.path = batch::PosterPath(clip.spec.output.path);
        poster.output.chunk.reset();
        poster.output.still = facts.first_frame + facts.frames / 2;
        MOCAP_TRY(RenderWith(&resources_, poster, clip.given, nullptr, nullptr));
        outputs->push_back(poster.output.path);
        spec::RenderSpec sheet = poster;
        sheet.output.still.reset();
        sheet.output.path = batch::SheetPath(clip.spec.output.path);
        sheet.output.chunk.reset();
        sheet.output.frames = spec::FrameRange{facts.first_frame, facts.first_frame + facts.frames};
        sheet.output.contact_sheet = kSheetLayout;
        const int width = clip.spec.output.width;
        const double scale =
            std::min(1.0, std::max<double>(kMinSheetTileWidth, width / kSheetTileDivisor) / width);
        auto tile = [&](int size) {
            return std::max(16, static_cast<int>(std::lround(size * scale / 2)) * 2);
        };
        sheet.output.width = tile(width);
        sheet.output.height = tile(clip.spec.output.height);
        MOCAP_TRY(RenderWith(&resources_, sheet, clip.given, nullptr, nullptr));
        outputs->push_back(sheet.output.path);
        return {};
    }

    // --chunk K/N: part K of the video, under OUTPUT.parts/, with its own record.
    core::Expected<void> RenderPart(batch::BatchClip& clip, const std::string& fingerprint,
                                    ClipResult* result) {
        const spec::Chunk part = *chunk_;
        spec::RenderSpec spec = clip.spec;
        spec.output.path = PartPath(clip.spec.output.path, part);
        const std::string part_fingerprint = PartFingerprint(fingerprint, part);
        if (auto record = batch::CompleteRecord(spec.output.path, part_fingerprint)) {
            Skipped(*record, result);
            return {};
        }
        MOCAP_TRY(MakeFolder(fs::path(spec.output.path).parent_path().string()));
        batch::ForgetClip(spec.output.path,
                          {spec.output.path, batch::RecordPath(spec.output.path)});
        spec.output.chunk = part;
        spec.output.empty_chunk_ok = true;
        if (part.index > 1) spec.actors.front().load.quiet = true;  // part 1 warns
        const auto start = std::chrono::steady_clock::now();
        MOCAP_ASSIGN_OR_RETURN(const RenderOutcome outcome,
                               RenderWith(&resources_, spec, clip.given, nullptr, nullptr));
        batch::ClipFacts facts = FactsOf(spec, outcome);
        facts.render_seconds = SecondsSince(start);
        std::vector<std::string> outputs;
        if (outcome.frames > 0) outputs.push_back(spec.output.path);
        MOCAP_TRY(Finish(spec.output.path, part_fingerprint, facts, outputs, result));
        if (outcome.frames == 0) result->status = ClipResult::Status::kPart;
        return {};
    }

    // Why part `part` (at `path`) cannot be joined: not there, or made from other settings.
    static core::Error MissingPart(const std::string& path, const spec::Chunk& part) {
        std::error_code ec;
        const bool other = fs::exists(batch::RecordPath(path), ec);
        return core::Error(
            core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
            other ? fmt::format("part {} of {} was rendered from other settings, inputs or tool "
                                "version (expected batch --chunk {}/{} with the same flags as "
                                "--join, or the same flags as the parts here)",
                                part.index, part.count, part.index, part.count)
                  : fmt::format("part {} of {} is missing or incomplete (expected batch --chunk "
                                "{}/{} to have rendered it)",
                                part.index, part.count, part.index, part.count));
    }

    static std::string PartFingerprint(const std::string& fingerprint, const spec::Chunk& part) {
        return fmt::format("{} part {}/{}", fingerprint, part.index, part.count);
    }

    // --join N: the N parts' videos joined into the clip's, then its poster and sheet.
    core::Expected<void> JoinParts(batch::BatchClip& clip, const std::string& fingerprint,
                                   ClipResult* result) {
        const spec::RenderSpec& spec = clip.spec;
        const auto start = std::chrono::steady_clock::now();
        std::vector<std::string> videos;
        std::optional<batch::ClipFacts> facts;
        for (int k = 1; k <= join_; ++k) {
            const spec::Chunk part{k, join_};
            const std::string path = PartPath(spec.output.path, part);
            auto record = batch::CompleteRecord(path, PartFingerprint(fingerprint, part));
            if (!record) return MissingPart(path, part);
            if (record->facts.frames == 0) continue;
            videos.push_back(path);
            if (!facts) {
                facts = record->facts;
            } else {
                facts->frames += record->facts.frames;
                facts->render_seconds += record->facts.render_seconds;
            }
        }
        if (!facts) {
            return core::Error(core::ErrorKind::kInput, core::FileLoc{spec.output.path, 0, 0},
                               "every part is empty");
        }
        facts->duration_s = facts->frames / facts->fps;
        batch::ForgetClip(spec.output.path, batch::ClipFiles(spec));
        video::ConfigureFfmpegLog(spec.output.verbose);  // FFmpeg's own lines only with -v
        MOCAP_TRY(video::ConcatVideos(videos, spec.output.path));
        result->joined_parts = static_cast<int>(videos.size());
        std::vector<std::string> outputs = {spec.output.path};
        auto finished = RenderPosterAndSheet(clip, *facts, &outputs);
        facts->render_seconds += SecondsSince(start);
        if (finished) finished = Finish(spec.output.path, fingerprint, *facts, outputs, result);
        if (!finished) {
            Discard(outputs);
            return finished;
        }
        RemoveParts(spec.output.path);  // joined: the parts are done with
        return {};
    }

    std::optional<spec::Chunk> chunk_;
    int join_ = 0;
    RenderResources resources_;  // one GL context for every clip
};

BatchRunner::BatchRunner(const BatchMode& mode) : impl_(std::make_unique<Impl>(mode)) {}
BatchRunner::~BatchRunner() = default;
ClipResult BatchRunner::Process(batch::BatchClip& clip) { return impl_->Process(clip); }

}  // namespace mocap::app
