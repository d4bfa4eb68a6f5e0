// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/report_files.h"

#include "compare/json_report.h"
#include "compare/junit_report.h"
#include "core/file_io.h"

namespace mocap::compare {
namespace {

core::Expected<void> WriteText(const std::string& path, const std::string& text,
                               std::span<const std::string> inputs) {
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile file, core::OutputFile::Create(path, inputs));
    file.Write(text);
    return file.Commit();
}

}  // namespace

core::Expected<ReportFiles> ReportFiles::Open(const ReportPaths& paths,
                                              std::span<const std::string> inputs) {
    if (paths.html == "-") {
        return core::Error(core::ErrorKind::kUsage,
                           "--html takes a folder (expected a folder's name, not '-')");
    }
    if (paths.json == "-" && paths.junit == "-") {
        return core::Error(core::ErrorKind::kUsage,
                           "--json - and --junit - both ask for standard output (expected one "
                           "of them there, the other in a file)");
    }
    ReportFiles files;
    files.paths_ = paths;
    files.inputs_.assign(inputs.begin(), inputs.end());
    for (const std::string* path : {&paths.json, &paths.junit}) {
        if (!path->empty() && *path != "-") MOCAP_TRY(core::CheckOutputPath(*path, inputs));
    }
    if (!paths.html.empty()) {
        MOCAP_ASSIGN_OR_RETURN(std::unique_ptr<HtmlReport> html, HtmlReport::Begin(paths.html));
        files.html_ = std::move(html);
    }
    return files;
}

DifferingFrame ReportFiles::Keeper(int entry) {
    if (!html_) return {};
    return html_->Keeper(entry);
}

core::Expected<void> ReportFiles::Write(std::span<const ReportEntry> entries) {
    if (!paths_.json.empty()) {
        MOCAP_TRY(WriteText(paths_.json,
                            JsonReport(entries).dump(
                                2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) +
                                "\n",
                            inputs_));
    }
    if (!paths_.junit.empty()) MOCAP_TRY(WriteText(paths_.junit, JunitReport(entries), inputs_));
    if (html_) MOCAP_TRY(html_->Finish(entries));
    return {};
}

}  // namespace mocap::compare
