// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// `golden check|update SOURCE --goldens DIR`: renders the frames SOURCE names (a scene, a batch
// manifest's clips, or a clip as `render` takes it; render flags apply over it, as in batch) to
// PNG in a fresh temporary folder, on one GL context, and then
//  - check: compares each golden's frames with DIR's (compare/golden_store.h), under the
//    thresholds of DIR/goldens.toml (the flags over them), prints what differs, with the renderer
//    next to the one that made the goldens, and writes the reports asked for;
//  - update: puts the frames in place of the goldens and records who rendered them.
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <stdlib.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>

#include "app/batch_runner.h"
#include "app/commands.h"
#include "app/exit_code.h"
#include "app/render_sinks.h"
#include "batch/clip_list.h"
#include "bvh/bvh_parser.h"
#include "compare/golden_store.h"
#include "compare/report_files.h"
#include "core/file_io.h"
#include "gl/context.h"
#include "pipeline/interrupt.h"
#include "spec/flag_reader.h"
#include "spec/look_preset.h"
#include "spec/manifest_reader.h"
#include "spec/scene_reader.h"
#include "spec/toml_spec_reader.h"

namespace mocap::app {
namespace {

namespace fs = std::filesystem;

// The render flags golden sets itself (the output) or that split a render.
constexpr std::string_view kNotGoldenFlags[] = {"path", "--json", "chunk"};

struct GoldenArgs {
    std::string action;  // "check" or "update"
    std::string first;   // a scene, a manifest, a skeleton or a BVH clip
    std::string motion;  // with a skeleton
    std::string goldens_dir;
    std::string name;  // one golden's name instead of the source's
    compare::ThresholdSettings thresholds;
    compare::ReportPaths reports;
    std::optional<spec::FlagReader> flags;
};

// One golden to render: its name and spec.
struct GoldenJob {
    std::string name;
    spec::RenderSpec spec;
    std::vector<spec::Origin> given;
};

core::Expected<bool> IsManifest(const std::string& path) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text,
                           core::ReadTextFile(path, spec::kMaxManifestBytes));
    MOCAP_ASSIGN_OR_RETURN(const toml::table root, spec::ParseToml(text, path));
    return root.contains("clip");
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

// The source's goldens, before the flags: a manifest's clips (named by their outputs, less the
// extension), a scene (by its file's name) or a clip (by its motion's).
core::Expected<std::vector<GoldenJob>> SourceJobs(const GoldenArgs& args) {
    std::vector<GoldenJob> jobs;
    if (spec::IsTomlPath(args.first) && !args.motion.empty()) {
        return core::Error(core::ErrorKind::kUsage,
                           "golden SCENE.toml takes no motion file (the scene names it)");
    }
    if (spec::IsTomlPath(args.first)) {
        MOCAP_ASSIGN_OR_RETURN(const bool manifest, IsManifest(args.first));
        if (manifest) {
            MOCAP_ASSIGN_OR_RETURN(batch::ClipList list,
                                   batch::ClipsFromManifest(args.first, std::nullopt));
            for (batch::BatchClip& clip : list.clips) {
                if (clip.error) return *clip.error;
                jobs.push_back({fs::path(clip.name).replace_extension("").generic_string(),
                                std::move(clip.spec), std::move(clip.given)});
            }
            return jobs;
        }
        GoldenJob job{Stem(args.first), {}, {}};
        MOCAP_TRY(spec::ReadSceneFile(args.first, &job.spec, &job.given));
        jobs.push_back(std::move(job));
        return jobs;
    }
    if (args.motion.empty() && !bvh::IsBvhPath(args.first)) {
        return core::Error(core::ErrorKind::kUsage,
                           "golden needs SCENE.toml, MANIFEST.toml, SKELETON.asf MOTION.amc or "
                           "CLIP.bvh");
    }
    GoldenJob job{Stem(args.motion.empty() ? args.first : args.motion), {}, {}};
    job.spec.actors.front().skeleton_path = args.first;
    job.spec.actors.front().motion_path = args.motion;
    jobs.push_back(std::move(job));
    return jobs;
}

// The goldens with the flags applied and their names checked.
core::Expected<std::vector<GoldenJob>> Jobs(const GoldenArgs& args) {
    MOCAP_ASSIGN_OR_RETURN(std::vector<GoldenJob> jobs, SourceJobs(args));
    if (!args.name.empty()) {
        if (jobs.size() != 1) {
            return core::Error(core::ErrorKind::kUsage,
                               fmt::format("--name names one golden; the manifest has {} clips "
                                           "(they are named by their outputs)",
                                           jobs.size()));
        }
        jobs.front().name = args.name;
    }
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        GoldenJob& job = jobs[i];
        MOCAP_TRY(compare::CheckGoldenName(job.name));
        for (std::size_t j = 0; j < i; ++j) {
            if (jobs[j].name == job.name) {
                return core::Error(core::ErrorKind::kUsage,
                                   fmt::format("two clips make golden '{}' (expected outputs of "
                                               "different names)",
                                               job.name));
            }
        }
        MOCAP_TRY(args.flags->Apply({&job.spec, &job.spec.actors.front()}, &job.given));
        spec::ApplyLookPreset(&job.spec, job.given);
        MOCAP_TRY(spec::CheckGiven(job.spec, job.given));
    }
    return jobs;
}

// A fresh folder (mkdtemp) removed with everything in it when this goes.
class TempFolder {
  public:
    static core::Expected<TempFolder> Make(const fs::path& parent, const std::string& prefix) {
        std::string pattern = (parent / (prefix + "XXXXXX")).string();
        if (!::mkdtemp(pattern.data())) {
            return core::Error(
                core::ErrorKind::kOutput, core::FileLoc{parent.string(), 0, 0},
                fmt::format("cannot make a temporary folder: {}", std::strerror(errno)));
        }
        TempFolder t;
        t.path_ = pattern;
        return t;
    }
    TempFolder(TempFolder&& o) noexcept : path_(std::move(o.path_)) { o.path_.clear(); }
    TempFolder& operator=(TempFolder&&) = delete;
    ~TempFolder() {
        std::error_code ec;
        if (!path_.empty()) fs::remove_all(path_, ec);
    }
    const std::string& path() const { return path_; }

  private:
    TempFolder() = default;
    std::string path_;
};

bool IsOneImage(const spec::RenderSpec& spec) {
    return spec.output.still || spec.output.contact_sheet || !spec.output.at_s.empty();
}

// `error` of golden `name`'s render, saying which golden when the error names no file.
core::Error InGolden(const std::string& name, const core::Error& error) {
    if (error.has_loc() || error.kind() == core::ErrorKind::kInterrupted) return error;
    return core::Error(error.kind(), fmt::format("golden {}: {}", name, error.message()));
}

// Renders the job's frames as PNG under `folder`; returns them as a comparison's side.
core::Expected<compare::CompareInput> RenderGolden(RenderResources* resources, GoldenJob* job,
                                                   const std::string& folder) {
    const bool single = IsOneImage(job->spec);
    job->spec.output.path = compare::GoldenPath(folder, job->name, single);
    job->spec.output.json = false;
    job->spec.actors.front().load.quiet = true;
    std::error_code ec;
    fs::create_directories(fs::path(job->spec.output.path).parent_path(), ec);
    auto rendered = RenderWith(resources, job->spec, job->given, stderr, nullptr);
    if (!rendered) return InGolden(job->name, rendered.error());
    return compare::ResolveCompareInput(job->spec.output.path);
}

compare::GoldenRecord RecordOf(const RenderResources& resources, int frames) {
    compare::GoldenRecord r;
    r.frames = frames;
    if (resources.context) {
        r.renderer = resources.context->renderer();
        r.gl_version = resources.context->version();
    }
    r.tool = fmt::format("mocap-render {}", MOCAP_VERSION);
    r.updated = fmt::format(
        "{:%Y-%m-%dT%H:%M:%SZ}",
        fmt::gmtime(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now())));
    return r;
}

std::string Describe(const compare::GoldenRecord& r) {
    return fmt::format("{}, OpenGL {}, {}", r.renderer, r.gl_version, r.tool);
}

// What to say beside a failed check: the renderer now, and the one that made the goldens.
std::string RendererNote(const compare::GoldenRecord& now,
                         const std::optional<compare::GoldenRecord>& recorded) {
    std::string note = fmt::format("rendered by {}", Describe(now));
    note += recorded ? fmt::format("\ngoldens by  {} (updated {})", Describe(*recorded),
                                   recorded->updated)
                     : "\ngoldens by  (not recorded in goldens.toml)";
    if (recorded &&
        (recorded->renderer != now.renderer || recorded->gl_version != now.gl_version)) {
        note += "\nthe renderers differ: see README, 'Goldens across machines'";
    }
    return note;
}

void PrintCheck(const compare::ReportEntry& e, const std::string& dir) {
    const compare::Comparison& c = e.comparison;
    const int differing = static_cast<int>(c.frames.size()) - c.Count(compare::FrameStatus::kPass);
    if (c.status == compare::FrameStatus::kPass) {
        fmt::print("golden {}: PASS ({} frame{})\n", e.name, c.frames.size(),
                   c.frames.size() == 1 ? "" : "s");
        return;
    }
    fmt::print("golden {}: {} ({} of {} frames)\n", e.name, compare::Verdict(c.status), differing,
               c.frames.size());
    if (c.a.files.empty()) {
        fmt::print("  no golden in {} yet: look at the frames, then run `golden update`\n", dir);
    } else {
        for (const compare::FrameResult& f : c.frames) {
            if (f.status != compare::FrameStatus::kPass) {
                fmt::print("  {}: {}: {}\n", f.Label(), compare::StatusName(f.status), f.why);
            }
        }
    }
    std::string note = e.note;
    for (std::size_t at = 0; (at = note.find('\n', at)) != std::string::npos; at += 3) {
        note.replace(at, 1, "\n  ");
    }
    fmt::print("  {}\n", note);
}

core::Expected<int> RunCheck(const GoldenArgs& args, std::vector<GoldenJob>& jobs) {
    std::error_code ec;
    if (!fs::is_directory(args.goldens_dir, ec)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{args.goldens_dir, 0, 0},
                           "is not a folder (expected the goldens' folder; `golden update` makes "
                           "it)");
    }
    MOCAP_ASSIGN_OR_RETURN(const compare::GoldenIndex index,
                           compare::ReadGoldenIndex(args.goldens_dir));
    // No report may replace what the check reads: the source, every file the renders read, the
    // goldens' folder.
    std::vector<std::string> inputs = {args.first, args.goldens_dir};
    for (const GoldenJob& job : jobs) {
        const std::vector<std::string> read = RenderInputs(job.spec);
        inputs.insert(inputs.end(), read.begin(), read.end());
    }
    MOCAP_ASSIGN_OR_RETURN(compare::ReportFiles reports,
                           compare::ReportFiles::Open(args.reports, inputs));
    MOCAP_ASSIGN_OR_RETURN(const TempFolder temp,
                           TempFolder::Make(fs::temp_directory_path(ec), "mocap-golden-"));
    RenderResources resources;
    std::vector<compare::ReportEntry> entries;
    compare::FrameStatus worst = compare::FrameStatus::kPass;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        GoldenJob& job = jobs[i];
        MOCAP_ASSIGN_OR_RETURN(const compare::CompareInput rendered,
                               RenderGolden(&resources, &job, temp.path()));
        MOCAP_ASSIGN_OR_RETURN(const compare::CompareInput golden,
                               compare::GoldenInput(args.goldens_dir, job.name));
        const compare::CompareOptions options = args.thresholds.Over(index.For(job.name)).Resolve();
        MOCAP_ASSIGN_OR_RETURN(
            compare::Comparison c,
            compare::Compare(golden, rendered, options, reports.Keeper(static_cast<int>(i))));
        // The rendered frames' files are gone with the temporary folder: not named in reports.
        c.b.text = "rendered by this check";
        for (compare::FrameResult& f : c.frames) f.b.file.clear();
        const auto it = index.goldens.find(job.name);
        std::string note;
        if (c.status != compare::FrameStatus::kPass) {
            note = RendererNote(RecordOf(resources, static_cast<int>(rendered.files.size())),
                                it == index.goldens.end() ? std::nullopt : it->second.record);
        }
        entries.push_back({job.name, std::move(c), std::move(note)});
        if (!reports.on_stdout()) PrintCheck(entries.back(), args.goldens_dir);
        worst = std::max(worst, entries.back().comparison.status);
    }
    MOCAP_TRY(reports.Write(entries));
    return ExitCodeOf(worst);
}

// Renders every golden first, so that a failed render replaces none; then replaces them one by
// one, each whole (a signal stops it between two goldens, not inside one).
core::Expected<int> RunUpdate(const GoldenArgs& args, std::vector<GoldenJob>& jobs) {
    MOCAP_TRY(MakeFolder(args.goldens_dir));
    // Rendered inside the folder, so that the frames are renamed into place.
    MOCAP_ASSIGN_OR_RETURN(const TempFolder temp, TempFolder::Make(args.goldens_dir, ".update-"));
    RenderResources resources;
    std::vector<compare::CompareInput> rendered;
    for (GoldenJob& job : jobs) {
        MOCAP_ASSIGN_OR_RETURN(compare::CompareInput frames,
                               RenderGolden(&resources, &job, temp.path()));
        rendered.push_back(std::move(frames));
    }
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        MOCAP_TRY(compare::CheckReplaceable(args.goldens_dir, jobs[i].name, rendered[i]));
    }
    for (std::size_t i = 0; i < jobs.size(); ++i) {
        if (const int signal = pipeline::InterruptGuard::received()) {
            return core::Error(core::ErrorKind::kInterrupted,
                               fmt::format("interrupted by {} with {} of {} goldens updated",
                                           core::SignalName(signal), i, jobs.size()));
        }
        const int frames = static_cast<int>(rendered[i].files.size());
        MOCAP_ASSIGN_OR_RETURN(
            const int changed,
            compare::ReplaceGolden(args.goldens_dir, jobs[i].name, rendered[i],
                                   RecordOf(resources, frames), args.thresholds));
        fmt::print("golden {}: {} ({} frame{}{})\n", jobs[i].name,
                   changed > 0 ? "updated" : "unchanged", frames, frames == 1 ? "" : "s",
                   changed > 0 ? fmt::format(", {} changed", changed) : "");
        std::fflush(stdout);
    }
    return 0;
}

// Reports are never written into the goldens' folder (over a golden, or goldens.toml).
core::Expected<void> CheckReportsOutsideGoldens(const GoldenArgs& args) {
    std::error_code ec;
    const fs::path goldens = fs::weakly_canonical(args.goldens_dir, ec);
    for (const std::string* path : {&args.reports.json, &args.reports.junit, &args.reports.html}) {
        if (path->empty() || *path == "-") continue;
        const fs::path p = fs::weakly_canonical(*path, ec);
        const auto [end, rest] = std::mismatch(goldens.begin(), goldens.end(), p.begin(), p.end());
        if (end == goldens.end()) {
            return core::Error(core::ErrorKind::kOutput, core::FileLoc{*path, 0, 0},
                               fmt::format("is in the goldens' folder '{}' (expected a report "
                                           "outside it)",
                                           args.goldens_dir));
        }
    }
    return {};
}

core::Expected<int> RunGolden(const GoldenArgs& args) {
    pipeline::InterruptGuard interrupt_guard;
    MOCAP_ASSIGN_OR_RETURN(std::vector<GoldenJob> jobs, Jobs(args));
    MOCAP_TRY(CheckReportsOutsideGoldens(args));
    if (args.action == "update") {
        if (!args.reports.json.empty() || !args.reports.junit.empty() ||
            !args.reports.html.empty()) {
            return core::Error(core::ErrorKind::kUsage,
                               "golden update writes no report (expected --json, --junit and "
                               "--html with golden check)");
        }
        return RunUpdate(args, jobs);
    }
    return RunCheck(args, jobs);
}

}  // namespace

Command AddGoldenCommand(CLI::App* app) {
    auto args = std::make_shared<GoldenArgs>();
    CLI::App* cmd = app->add_subcommand(
        "golden",
        "Render what a scene, manifest or clip names and check it against stored golden frames "
        "(golden check; exit as compare) or replace them (golden update)");
    cmd->add_option("action", args->action, "check or update")
        ->required()
        ->check(CLI::IsMember({"check", "update"}));
    cmd->add_option("source", args->first,
                    "A scene (.toml), a batch manifest (.toml), an ASF skeleton or a BVH clip")
        ->required();
    cmd->add_option("motion", args->motion, "AMC motion file (with an ASF skeleton)");
    CLI::App* golden = cmd->add_option_group("Goldens");
    golden
        ->add_option("--goldens", args->goldens_dir,
                     "The goldens' folder (NAME.png or NAME.0001.png ..., and goldens.toml)")
        ->required();
    golden->add_option("--name", args->name,
                       "The golden's name (default: the scene's or motion's file name, a "
                       "manifest clip's output less its extension)");
    AddThresholdOptions(cmd, &args->thresholds);
    AddReportOptions(cmd, &args->reports);
    args->flags.emplace(cmd, spec::kRenderCommand, kNotGoldenFlags);
    return {cmd, [args] { return RunGolden(*args); }};
}

}  // namespace mocap::app
