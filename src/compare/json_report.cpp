// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/json_report.h"

#include <cmath>

namespace mocap::compare {
namespace {

using Json = nlohmann::ordered_json;

Json Number(double v) { return std::isfinite(v) ? Json(v) : Json(); }

Json Side(const FrameSide& s) {
    Json j = Json::object();
    j["number"] = s.number ? Json(*s.number) : Json();
    if (!s.file.empty()) j["file"] = s.file;
    if (!std::isnan(s.time_s)) j["time_s"] = s.time_s;
    j["width"] = s.width;
    j["height"] = s.height;
    return j;
}

Json Frame(const FrameResult& f) {
    Json j = {{"index", f.index},
              {"label", f.Label()},
              {"status", StatusName(f.status)},
              {"a", Side(f.a)},
              {"b", Side(f.b)}};
    if (!f.why.empty()) j["why"] = f.why;
    if (f.pixels) {
        const io::CompareResult& p = *f.pixels;
        j["mean_error"] = p.mean_error;
        j["rms_error"] = p.rms_error;
        j["max_error"] = p.max_error;
        j["max_at"] = {p.max_x, p.max_y, p.max_channel};
        j["failing_pixels"] = p.failing_pixels;
        j["failing_percent"] = p.failing_percent;
        j["warning_pixels"] = p.warning_pixels;
    }
    if (f.scores) {
        j["ssim"] = Number(f.scores->ssim);
        j["ssim_db"] = Number(f.scores->ssim_db);
        j["psnr_db"] = Number(f.scores->psnr_db);
        j["mse"] = f.scores->mse;
    }
    return j;
}

Json Input(const CompareInput& in) { return {{"path", in.text}, {"kind", InputKindName(in.kind)}}; }

Json Entry(const ReportEntry& e) {
    const Comparison& c = e.comparison;
    const io::CompareThresholds& t = c.options.pixels;
    Json thresholds = {
        {"fail", t.fail}, {"failpercent", t.fail_percent}, {"hardfail", t.hard_fail},
        {"warn", t.warn}, {"warnpercent", t.warn_percent}, {"hardwarn", t.hard_warn}};
    thresholds["min_ssim"] = c.options.min_ssim ? Json(*c.options.min_ssim) : Json();
    thresholds["min_psnr_db"] = c.options.min_psnr_db ? Json(*c.options.min_psnr_db) : Json();
    Json counts = Json::object();
    for (FrameStatus s :
         {FrameStatus::kPass, FrameStatus::kWarn, FrameStatus::kFail, FrameStatus::kTime,
          FrameStatus::kMissing, FrameStatus::kExtra, FrameStatus::kSize}) {
        counts[StatusName(s)] = c.Count(s);
    }
    const ScoreSummary s = Summarise(c);
    Json frames = Json::array();
    for (const FrameResult& f : c.frames) frames.push_back(Frame(f));
    Json j = {{"name", e.name},
              {"a", Input(c.a)},
              {"b", Input(c.b)},
              {"status", StatusName(c.status)},
              {"verdict", Verdict(c.status)},
              {"thresholds", thresholds},
              {"frames_compared", c.frames.size()},
              {"counts", counts},
              {"ssim_mean", s.ssim_scored ? Json(s.ssim_mean) : Json()},
              {"ssim_lowest", s.ssim_scored ? Json(s.ssim_low) : Json()},
              {"psnr_overall_db", s.scored ? Number(s.psnr_overall_db) : Json()},
              {"psnr_lowest_db", s.scored ? Number(s.psnr_low_db) : Json()}};
    if (!e.note.empty()) j["note"] = e.note;
    j["frames"] = std::move(frames);
    return j;
}

}  // namespace

nlohmann::ordered_json JsonReport(std::span<const ReportEntry> entries) {
    Json all = Json::array();
    FrameStatus worst = FrameStatus::kPass;
    for (const ReportEntry& e : entries) {
        all.push_back(Entry(e));
        worst = std::max(worst, e.comparison.status);
    }
    return {{"status", StatusName(worst)}, {"verdict", Verdict(worst)}, {"comparisons", all}};
}

}  // namespace mocap::compare
