// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/report_files.h"

#include <fmt/format.h>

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

// Two reports may not share a file, nor one go into the HTML report's folder.
core::Expected<void> CheckDistinct(const ReportPaths& paths) {
    const bool both = !paths.json.empty() && !paths.junit.empty();
    if (both && (paths.json == paths.junit ||
                 (paths.json != "-" && core::IsWithin(paths.json, paths.junit)))) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("--json and --junit both name '{}' (expected a file "
                                       "each)",
                                       paths.json));
    }
    for (const std::string* file : {&paths.json, &paths.junit}) {
        if (!paths.html.empty() && !file->empty() && *file != "-" &&
            core::IsWithin(*file, paths.html)) {
            return core::Error(core::ErrorKind::kUsage,
                               fmt::format("'{}' is in the HTML report's folder '{}' (expected "
                                           "it elsewhere: the report replaces what it wrote)",
                                           *file, paths.html));
        }
    }
    return {};
}

}  // namespace

core::Expected<ReportFiles> ReportFiles::Open(const ReportPaths& asked,
                                              std::span<const std::string> inputs) {
    if (asked.html == "-") {
        return core::Error(core::ErrorKind::kUsage,
                           "--html takes a folder (expected a folder's name, not '-')");
    }
    ReportPaths paths = asked;  // a name for standard output counts as "-"
    for (std::string* file : {&paths.json, &paths.junit}) {
        if (!file->empty() && *file != "-" && core::IsStandardOutput(*file)) {
            file->assign(1, '-');  // not `= "-"`: GCC 12 warns falsely (-Wrestrict)
        }
    }
    if (paths.json == "-" && paths.junit == "-") {
        return core::Error(core::ErrorKind::kUsage,
                           "--json and --junit both ask for standard output (expected one of "
                           "them there, the other in a file)");
    }
    MOCAP_TRY(CheckDistinct(paths));
    ReportFiles files;
    files.paths_ = paths;
    files.inputs_.assign(inputs.begin(), inputs.end());
    for (const std::string* path : {&paths.json, &paths.junit}) {
        if (!path->empty() && *path != "-") MOCAP_TRY(core::CheckOutputPath(*path, inputs));
    }
    if (!paths.html.empty()) {
        MOCAP_ASSIGN_OR_RETURN(std::unique_ptr<HtmlReport> html,
                               HtmlReport::Begin(paths.html, inputs));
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
