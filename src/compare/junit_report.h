// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The comparison as a JUnit XML report, the format CI servers (Jenkins, GitLab, GitHub actions'
// test reporters) read: one <testsuite> per entry, one <testcase> per frame, a <failure> with the
// figures for each frame that fails (warnings are passing cases with a line in <system-out>).
// It follows Ant's JUnit schema (windyroad's JUnit.xsd, whose <testsuites> children also carry
// `package` and `id`), and Jenkins' jenkins-junit.xsd, which also allows the totals on
// <testsuites>: every testsuite has name, package, id, timestamp, hostname, tests, failures,
// errors and time, a <properties> (the inputs and thresholds), and <system-out>/<system-err>.
// Written with pugixml, so every value is escaped as XML needs.
#pragma once

#include <span>
#include <string>

#include "compare/report_entry.h"

namespace mocap::compare {

// The report's text (UTF-8, with an XML declaration).
std::string JunitReport(std::span<const ReportEntry> entries);

}  // namespace mocap::compare
