// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The report files a comparison writes when asked (--json, --junit, --html), shared by `compare`
// and `golden check`. JSON and JUnit go through core::OutputFile (whole or not at all; "-" is
// standard output); the HTML report's pictures are kept while the comparison runs.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "compare/html_report.h"
#include "compare/report_entry.h"

namespace mocap::compare {

struct ReportPaths {
    std::string json;   // "" none, "-" standard output
    std::string junit;  // "" none, "-" standard output
    std::string html;   // a folder; "" none
};

class ReportFiles {
  public:
    // Checks the paths (none may be one of `inputs`, two reports never one file, one at most on
    // standard output; the HTML report's folder new, empty or an earlier report holding no
    // input) and opens the HTML report's folder.
    static core::Expected<ReportFiles> Open(const ReportPaths& paths,
                                            std::span<const std::string> inputs);

    // A report goes to standard output ("-", or a name for it): the command prints no text there.
    bool on_stdout() const { return paths_.json == "-" || paths_.junit == "-"; }

    // The callback that keeps entry `entry`'s worst pictures for the HTML report (none without).
    DifferingFrame Keeper(int entry);

    // Writes every report asked for.
    core::Expected<void> Write(std::span<const ReportEntry> entries);

  private:
    ReportPaths paths_;
    std::vector<std::string> inputs_;
    std::shared_ptr<HtmlReport> html_;
};

}  // namespace mocap::compare
