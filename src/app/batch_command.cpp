// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `batch`: many clips in one process, on one GL context. Each clip is a render spec (a manifest
// row, or a clip found in a folder tree); each video clip also gets a poster still and a contact
// sheet beside it. Every clip is resumable (batch/clip_record.h): a re-run skips what is complete
// and redoes what is not. A clip that fails is reported and the batch goes on; the exit code
// says whether all succeeded. --shard takes a slice of the clips, --chunk a part of each clip's
// frames (a Slurm array's task), --join joins the parts.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <system_error>

#include "app/batch_runner.h"
#include "app/commands.h"
#include "app/exit_code.h"
#include "batch/clip_list.h"
#include "batch/gallery.h"
#include "core/file_io.h"
#include "pipeline/interrupt.h"
#include "spec/flag_reader.h"
#include "spec/look_preset.h"
#include "spec/scene_reader.h"
#include "video/muxer.h"

namespace mocap::app {
namespace {
namespace fs = std::filesystem;

// The render flags batch gives another meaning, or that make no sense for many clips.
constexpr std::string_view kNotBatchFlags[] = {"path",  "--json",        "chunk",
                                               "frame", "contact_sheet", "at"};

struct BatchArgs {
    std::string source;      // a manifest (.toml) or a folder of clips
    std::string output_dir;  // required with a folder
    std::string shard_text, chunk_text;
    std::string container;  // a folder's videos: mp4, mkv, mov or webm ("": mkv when lossless)
    int join = 0;           // --join N: the number of parts
    bool list = false, json = false, gallery = false;
    std::optional<spec::FlagReader> flags;
};

// `--shard K/N` or `--chunk K/N` (spec::ParseChunk), its error naming the flag.
core::Expected<spec::Chunk> ParseKOfN(std::string_view flag, const std::string& text) {
    auto parsed = spec::ParseChunk(text);
    if (!parsed) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("{} {}", flag, parsed.error().message()));
    }
    return *parsed;
}

// The clips the arguments name, with the flags applied over each, outputs checked for clashes,
// and the shard taken.
core::Expected<batch::ClipList> ListClips(const BatchArgs& args, bool lossless) {
    const std::optional<std::string> out_dir =
        args.output_dir.empty() ? std::nullopt : std::optional<std::string>(args.output_dir);
    batch::ClipList list;
    if (spec::IsTomlPath(args.source)) {
        MOCAP_ASSIGN_OR_RETURN(list, batch::ClipsFromManifest(args.source, out_dir));
    } else {
        std::error_code ec;
        if (fs::exists(args.source, ec) && !fs::is_directory(args.source, ec)) {
            return core::Error(core::ErrorKind::kUsage,
                               fmt::format("batch needs a manifest (.toml) or a folder of clips "
                                           "(got '{}')",
                                           args.source));
        }
        if (!out_dir) {
            return core::Error(core::ErrorKind::kUsage,
                               "batch DIR needs -o OUTDIR (the tree of videos it writes)");
        }
        const std::string container =
            args.container.empty() ? (lossless ? "mkv" : "mp4") : args.container;
        MOCAP_ASSIGN_OR_RETURN(list,
                               batch::ClipsFromDirectory(args.source, *out_dir, "." + container));
    }
    const std::string flags = args.flags->GivenText();
    for (batch::BatchClip& clip : list.clips) {
        clip.asked += "\nflags " + flags;
        if (clip.error) continue;
        auto applied = args.flags->Apply({&clip.spec, &clip.spec.actors.front()}, &clip.given);
        if (applied) {
            spec::ApplyLookPreset(&clip.spec, clip.given);
            applied = spec::CheckGiven(clip.spec, clip.given);
        }
        if (!applied) clip.error = applied.error();
    }
    batch::RefuseSharedOutputs(&list.clips);
    if (!args.shard_text.empty()) {
        MOCAP_ASSIGN_OR_RETURN(const spec::Chunk shard, ParseKOfN("--shard", args.shard_text));
        list.clips = batch::ShardOf(std::move(list.clips), shard);
    }
    return list;
}

void PrintClipLine(std::FILE* log, int i, int n, const batch::BatchClip& clip,
                   const ClipResult& r) {
    std::string what;
    if (r.status == ClipResult::Status::kFailed) {
        what = fmt::format("FAILED: {}", r.error);
    } else if (r.status == ClipResult::Status::kSkipped) {
        what = "up to date, skipped";
    } else if (r.status == ClipResult::Status::kPart) {
        what = "nothing in this part";
    } else {
        const int frames = r.facts ? r.facts->frames : 0;
        what = r.joined_parts > 0
                   ? fmt::format("joined {} parts, {} frames, in {:.2f} s", r.joined_parts, frames,
                                 r.seconds)
                   : fmt::format("rendered {} frames in {:.2f} s", frames, r.seconds);
    }
    fmt::print(log, "[{}/{}] {}: {}\n", i + 1, n, core::OneLine(clip.name), core::OneLine(what));
    std::fflush(log);
}

nlohmann::ordered_json JsonSummary(const std::vector<batch::BatchClip>& clips,
                                   const std::vector<ClipResult>& results, double seconds) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    int counts[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < results.size(); ++i) {
        const ClipResult& r = results[i];
        ++counts[static_cast<int>(r.status)];
        nlohmann::ordered_json row = {
            {"name", clips[i].name},          {"output", clips[i].spec.output.path},
            {"status", StatusName(r.status)}, {"frames", r.facts ? r.facts->frames : 0},
            {"seconds", r.seconds},           {"bytes", r.bytes}};
        row["error"] = r.error.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(r.error);
        rows.push_back(std::move(row));
    }
    return {{"clips", rows},
            {"rendered", counts[0]},
            {"skipped", counts[1]},
            {"failed", counts[2]},
            {"seconds", seconds}};
}

std::vector<batch::GalleryEntry> GalleryEntries(const std::vector<batch::BatchClip>& clips,
                                                const std::vector<ClipResult>& results) {
    std::vector<batch::GalleryEntry> entries;
    for (std::size_t i = 0; i < clips.size(); ++i) {
        batch::GalleryEntry e;
        e.name = clips[i].name;
        e.failed = results[i].status == ClipResult::Status::kFailed;
        e.error = results[i].error;
        e.facts = results[i].facts;
        const std::string& output = clips[i].spec.output.path;
        if (!e.failed && video::IsVideoPath(output)) {
            e.video = output;
            e.poster = batch::PosterPath(output);
            e.sheet = batch::SheetPath(output);
        }
        entries.push_back(std::move(e));
    }
    return entries;
}

// The run's kInterrupted error once a signal came, at clip `i` of `n`.
core::Expected<void> CheckInterrupted(const batch::BatchClip& clip, int i, int n) {
    const int signal = pipeline::InterruptGuard::received();
    if (!signal) return {};
    return core::Error(core::ErrorKind::kInterrupted,
                       fmt::format("interrupted by {} at {} (clip {} of {}); finished clips are "
                                   "kept: run the same batch again to resume",
                                   core::SignalName(signal), clip.name, i + 1, n));
}

// The options that do not go together; the chunk asked for, if any.
core::Expected<std::optional<spec::Chunk>> CheckOptions(const BatchArgs& args) {
    std::optional<spec::Chunk> chunk;
    if (!args.chunk_text.empty()) {
        MOCAP_ASSIGN_OR_RETURN(chunk, ParseKOfN("--chunk", args.chunk_text));
    }
    if (chunk && args.join > 0) {
        return core::Error(core::ErrorKind::kUsage, "--chunk and --join are separate steps");
    }
    if (args.gallery && args.output_dir.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "--gallery needs -o OUTDIR (it writes OUTDIR/index.html)");
    }
    if (args.gallery && !args.shard_text.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "--gallery shows every clip: write it without --shard (as "
                           "scripts/slurm/submit's last job does)");
    }
    return chunk;
}

core::Expected<int> RunBatch(const BatchArgs& args) {
    MOCAP_ASSIGN_OR_RETURN(const std::optional<spec::Chunk> chunk, CheckOptions(args));
    // The flags over a default spec: a bad one fails the batch, not each clip.
    spec::RenderSpec probe;
    std::vector<spec::Origin> probe_given;
    MOCAP_TRY(args.flags->Apply({&probe, &probe.actors.front()}, &probe_given));
    const bool quiet = probe.actors.front().load.quiet;
    MOCAP_ASSIGN_OR_RETURN(batch::ClipList list, ListClips(args, probe.video.lossless));
    if (!args.list && !args.output_dir.empty()) MOCAP_TRY(MakeFolder(args.output_dir));
    if (args.list) {
        for (const batch::BatchClip& clip : list.clips) fmt::print("{}\n", clip.name);
        return 0;
    }
    pipeline::InterruptGuard interrupt_guard;
    BatchRunner run(BatchMode{chunk, args.join});
    std::vector<ClipResult> results;
    const auto start = std::chrono::steady_clock::now();
    const int n = static_cast<int>(list.clips.size());
    bool failed = false;
    for (int i = 0; i < n; ++i) {
        MOCAP_TRY(CheckInterrupted(list.clips[i], i, n));
        results.push_back(run.Process(list.clips[i]));
        const bool clip_failed = results.back().status == ClipResult::Status::kFailed;
        // Stopped by a signal: the clip is not at fault, the run is.
        if (clip_failed) MOCAP_TRY(CheckInterrupted(list.clips[i], i, n));
        failed = failed || clip_failed;
        if (!quiet || clip_failed) PrintClipLine(stderr, i, n, list.clips[i], results.back());
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (args.gallery) {
        MOCAP_TRY(
            batch::WriteGallery(args.output_dir, list.title, GalleryEntries(list.clips, results)));
    }
    if (args.json) {
        fmt::print("{}\n",
                   JsonSummary(list.clips, results, seconds)
                       .dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
    }
    return static_cast<int>(failed ? ExitCode::kBatchFailed : ExitCode::kOk);
}

}  // namespace

Command AddBatchCommand(CLI::App* app) {
    auto args = std::make_shared<BatchArgs>();
    CLI::App* cmd = app->add_subcommand(
        "batch",
        "Render many clips in one process: a manifest (.toml) of clips, or every clip in a folder "
        "tree (-o OUTDIR mirrors it); resumable, --shard/--chunk for cluster arrays; exit 7 when "
        "a clip failed");
    cmd->add_option("source", args->source, "A batch manifest (.toml), or a folder of clips")
        ->required();
    CLI::App* batch = cmd->add_option_group("Batch");
    batch->add_option("-o,--output", args->output_dir,
                      "Folder of the outputs (a folder's clips mirror its tree here; a "
                      "manifest's relative outputs land here)");
    batch
        ->add_option("--container", args->container,
                     "A folder's videos: mp4 (default), mkv (default with --lossless), mov or "
                     "webm")
        ->check(CLI::IsMember({"mp4", "mkv", "mov", "webm"}));
    batch
        ->add_option("--shard", args->shard_text,
                     "Only shard K of N of the clips (1-based; clips K, K+N, K+2N, ...)")
        ->type_name("K/N");
    batch
        ->add_option("--chunk", args->chunk_text,
                     "Only part K of N of each video (cut on key frames), under OUTPUT.parts/")
        ->type_name("K/N");
    batch
        ->add_option("--join", args->join,
                     "Join each video's N parts (rendered with --chunk K/N) into it")
        ->type_name("N")
        ->check(CLI::Range(1, spec::kMaxChunks));
    batch->add_flag("--list", args->list, "Print the clips (the shard's) and render nothing");
    batch->add_flag("--json", args->json,
                    "Print a JSON summary: per clip status, frames, seconds, bytes, error");
    batch->add_flag("--gallery", args->gallery,
                    "Write OUTDIR/index.html: a poster per clip, its facts and links");
    args->flags.emplace(cmd, spec::kRenderCommand, kNotBatchFlags);
    return {cmd, [args]() -> core::Expected<int> { return RunBatch(*args); }};
}

}  // namespace mocap::app
