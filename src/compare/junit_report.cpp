// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/junit_report.h"

#include <fmt/format.h>
#include <unistd.h>

#include <ctime>
#include <pugixml.hpp>
#include <sstream>

namespace mocap::compare {
namespace {

// Now, as the schema's timestamp wants it: ISO 8601 with no zone (UTC).
std::string Timestamp() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &utc);
    return text;
}

std::string Hostname() {
    char name[256] = {0};
    if (gethostname(name, sizeof(name) - 1) != 0 || !name[0]) return "localhost";
    return name;
}

bool Fails(FrameStatus s) { return s != FrameStatus::kPass && s != FrameStatus::kWarn; }

void AddProperty(pugi::xml_node properties, const char* name, const std::string& value) {
    pugi::xml_node p = properties.append_child("property");
    p.append_attribute("name") = name;
    p.append_attribute("value") = value.c_str();
}

std::string Figures(const FrameResult& f) {
    std::string text;
    if (f.pixels) {
        text += fmt::format("mean error {:.6g}, RMS error {:.6g}, max error {:.6g} at ({}, {})\n",
                            f.pixels->mean_error, f.pixels->rms_error, f.pixels->max_error,
                            f.pixels->max_x, f.pixels->max_y);
        text += fmt::format("{} pixels ({:.4g}%) over the fail threshold\n",
                            f.pixels->failing_pixels, f.pixels->failing_percent);
    }
    if (f.scores) {
        text +=
            fmt::format("SSIM {}, PSNR {:.2f} dB, MSE {:.4g}\n",
                        std::isfinite(f.scores->ssim)
                            ? fmt::format("{:.6f} ({:.3f} dB)", f.scores->ssim, f.scores->ssim_db)
                            : std::string("n/a"),
                        f.scores->psnr_db, f.scores->mse);
    }
    if (!f.a.file.empty()) text += "A: " + f.a.file + "\n";
    if (!f.b.file.empty()) text += "B: " + f.b.file + "\n";
    return text;
}

// A <testsuite> under <testsuites>: junit-4.xsd (the schema Jenkins and GitLab read) wants its
// `package` and `id` there too.
void AddSuite(pugi::xml_node root, int id, const ReportEntry& e, const std::string& timestamp,
              const std::string& host) {
    const Comparison& c = e.comparison;
    int failures = 0;
    double seconds = 0;
    for (const FrameResult& f : c.frames) {
        failures += Fails(f.status) ? 1 : 0;
        seconds += f.seconds;
    }
    pugi::xml_node suite = root.append_child("testsuite");
    suite.append_attribute("name") = e.name.c_str();
    suite.append_attribute("package") = "mocap-render";
    suite.append_attribute("id") = id;
    suite.append_attribute("timestamp") = timestamp.c_str();
    suite.append_attribute("hostname") = host.c_str();
    suite.append_attribute("tests") = static_cast<long long>(c.frames.size());
    suite.append_attribute("failures") = failures;
    suite.append_attribute("errors") = 0;
    suite.append_attribute("time") = fmt::format("{:.3f}", seconds).c_str();
    pugi::xml_node properties = suite.append_child("properties");
    AddProperty(properties, "a", c.a.text);
    AddProperty(properties, "b", c.b.text);
    AddProperty(properties, "fail", fmt::format("{:g}", c.options.pixels.fail));
    AddProperty(properties, "failpercent", fmt::format("{:g}", c.options.pixels.fail_percent));
    AddProperty(properties, "hardfail", fmt::format("{:g}", c.options.pixels.hard_fail));
    std::string out = e.note.empty() ? "" : e.note + "\n";
    for (const FrameResult& f : c.frames) {
        pugi::xml_node tc = suite.append_child("testcase");
        tc.append_attribute("name") = f.Label().c_str();
        tc.append_attribute("classname") = e.name.c_str();
        tc.append_attribute("time") = fmt::format("{:.3f}", f.seconds).c_str();
        if (Fails(f.status)) {
            pugi::xml_node failure = tc.append_child("failure");
            failure.append_attribute("message") = f.why.c_str();
            failure.append_attribute("type") = StatusName(f.status);
            failure.text() = Figures(f).c_str();
        } else if (f.status == FrameStatus::kWarn) {
            out += fmt::format("{}: warning: {}\n", f.Label(), f.why);
        }
    }
    suite.append_child("system-out").text() = out.c_str();
    suite.append_child("system-err");
}

}  // namespace

std::string JunitReport(std::span<const ReportEntry> entries) {
    pugi::xml_document doc;
    pugi::xml_node decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "UTF-8";
    pugi::xml_node root = doc.append_child("testsuites");
    const std::string timestamp = Timestamp(), host = Hostname();
    int tests = 0, failures = 0;
    double seconds = 0;
    for (const ReportEntry& e : entries) {
        AddSuite(root, static_cast<int>(&e - entries.data()), e, timestamp, host);
        for (const FrameResult& f : e.comparison.frames) {
            ++tests;
            failures += Fails(f.status) ? 1 : 0;
            seconds += f.seconds;
        }
    }
    root.append_attribute("name") = "mocap-render";
    root.append_attribute("tests") = tests;
    root.append_attribute("failures") = failures;
    root.append_attribute("errors") = 0;
    root.append_attribute("time") = fmt::format("{:.3f}", seconds).c_str();
    std::ostringstream text;
    doc.save(text, "  ", pugi::format_default, pugi::encoding_utf8);
    return text.str();
}

}  // namespace mocap::compare
