// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/html_report.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "core/file_io.h"
#include "core/html.h"
#include "io/image_file.h"

namespace mocap::compare {
namespace {

namespace fs = std::filesystem;
using core::HtmlEscape;

// How bad a frame is, for "worst first": its status, then its SSIM (lower is worse).
struct Badness {
    FrameStatus status;
    double ssim;
    bool operator<(const Badness& o) const {
        return status != o.status ? status < o.status : ssim > o.ssim;
    }
};

Badness BadnessOf(const FrameResult& f) {
    return {f.status, f.scores && std::isfinite(f.scores->ssim) ? f.scores->ssim : 0.0};
}

// |a - b| per channel times kDiffGain, opaque.
core::Image Difference(const core::Image& a, const core::Image& b) {
    core::Image d(a.width(), a.height());
    for (std::size_t i = 0; i < d.size_bytes(); i += 4) {
        for (int c = 0; c < 3; ++c) {
            const float v = std::abs(float(a.data()[i + c]) - float(b.data()[i + c])) * kDiffGain;
            d.data()[i + c] = static_cast<std::uint8_t>(std::min(255.0f, v));
        }
        d.data()[i + 3] = 255;
    }
    return d;
}

std::string FrameStem(int entry, int index) { return fmt::format("e{}/f{}", entry, index); }

constexpr std::string_view kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 0 24px 48px; color: #222; background: #f6f6f4; }
h1 { font-size: 20px; margin: 16px 0 8px; }
h2 { font-size: 16px; margin: 32px 0 8px; font-family: ui-monospace, monospace; }
h3 { font-size: 14px; margin: 20px 0 6px; }
table { border-collapse: collapse; background: #fff; margin: 8px 0; }
td, th { border: 1px solid #ddd; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #eee; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { color: #176b2c; } .warn { color: #9a6700; } .bad { color: #b00020; font-weight: 600; }
.note { color: #555; white-space: pre-wrap; font-family: ui-monospace, monospace; font-size: 12px; }
.frame { background: #fff; border: 1px solid #ddd; border-radius: 6px; padding: 8px 12px; margin: 12px 0; }
.trio { display: flex; gap: 8px; flex-wrap: wrap; }
figure { margin: 0; } figure img { display: block; max-width: 420px; height: auto; border: 1px solid #ccc; }
figcaption { font-size: 12px; color: #555; }
.stack { position: relative; display: inline-block; margin-top: 8px; }
.stack img { display: block; max-width: 860px; height: auto; }
.stack img.over { position: absolute; left: 0; top: 0; }
.stack .line { position: absolute; top: 0; bottom: 0; width: 2px; background: #f0f; }
.controls { font-size: 12px; color: #555; }
svg { background: #fff; border: 1px solid #ddd; }
)";

constexpr std::string_view kScript = R"(
for (const view of document.querySelectorAll('.stack')) {
  const over = view.querySelector('img.over'), line = view.querySelector('.line');
  const slider = view.parentElement.querySelector('input[type=range]');
  const blink = view.parentElement.querySelector('input[type=checkbox]');
  const show = p => { over.style.clipPath = 'inset(0 ' + (100 - p) + '% 0 0)'; line.style.left = p + '%'; };
  slider.addEventListener('input', () => show(slider.value));
  show(slider.value);
  let timer = null;
  blink.addEventListener('change', () => {
    clearInterval(timer);
    line.style.display = blink.checked ? 'none' : '';
    if (!blink.checked) { over.style.visibility = ''; show(slider.value); return; }
    over.style.clipPath = 'none';
    timer = setInterval(() => { over.style.visibility = over.style.visibility ? '' : 'hidden'; }, 500);
  });
}
window.addEventListener('load', () => {
  const images = [...document.images];
  document.body.dataset.images = images.length;
  document.body.dataset.broken = images.filter(i => i.complete && i.naturalWidth === 0).length;
});
)";

// Marks a page as this report, so that a later report may replace it (and nothing else).
constexpr std::string_view kGenerator = R"(<meta name="generator" content="mocap-render compare">)";

// A folder the report may be written into: new, empty, or holding an earlier report (whose
// index.html and frames/ it replaces; the folder's other files stay).
core::Expected<void> CheckReportFolder(const fs::path& dir) {
    std::error_code ec;
    if (!fs::exists(dir, ec) || fs::is_empty(dir, ec)) return {};
    const fs::path page = dir / "index.html";
    if (fs::is_regular_file(page, ec)) {
        auto text = core::ReadTextFile(page.string(), std::uint64_t{64} << 20);
        if (text && text->find(kGenerator) != std::string::npos) return {};
    }
    return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir.string(), 0, 0},
                       "holds files that are not a mocap-render report (expected a new or empty "
                       "folder, or an earlier report, which is replaced)");
}

const char* StatusClass(FrameStatus s) {
    if (s == FrameStatus::kPass) return "pass";
    if (s == FrameStatus::kWarn) return "warn";
    return "bad";
}

std::string Fixed(double v, int digits) {
    if (std::isinf(v)) return "&infin;";
    if (std::isnan(v)) return "n/a";
    return fmt::format("{:.{}f}", v, digits);
}

// SSIM (blue) and PSNR (orange) over the frames, each on its own scale; frames that did not pass
// marked in red on the SSIM line.
std::string Plot(const Comparison& c) {
    std::vector<const FrameResult*> scored;
    for (const FrameResult& f : c.frames) {
        if (f.scores && std::isfinite(f.scores->ssim)) scored.push_back(&f);
    }
    if (scored.size() < 2) return "";
    constexpr double kW = 860, kH = 180, kPad = 36;
    double ssim_lo = 1, psnr_lo = 1e9, psnr_hi = -1e9;
    for (const FrameResult* f : scored) {
        ssim_lo = std::min(ssim_lo, f->scores->ssim);
        if (std::isfinite(f->scores->psnr_db)) {
            psnr_lo = std::min(psnr_lo, f->scores->psnr_db);
            psnr_hi = std::max(psnr_hi, f->scores->psnr_db);
        }
    }
    ssim_lo = std::min(ssim_lo, 0.999) - 1e-3;
    if (psnr_hi < psnr_lo) psnr_lo = psnr_hi = 60;
    psnr_hi += 1;
    psnr_lo -= 1;
    const int last = c.frames.back().index;
    auto x = [&](int index) { return kPad + (kW - 2 * kPad) * index / std::max(last, 1); };
    auto y = [&](double v, double lo, double hi) {
        return kH - kPad / 2 - (kH - kPad) * std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    };
    std::string ssim_line, psnr_line, marks;
    for (const FrameResult* f : scored) {
        const double px = x(f->index);
        ssim_line += fmt::format("{:.1f},{:.1f} ", px, y(f->scores->ssim, ssim_lo, 1.0));
        const double p = std::isfinite(f->scores->psnr_db) ? f->scores->psnr_db : psnr_hi;
        psnr_line += fmt::format("{:.1f},{:.1f} ", px, y(p, psnr_lo, psnr_hi));
        if (f->status != FrameStatus::kPass) {
            marks += fmt::format(
                R"(<circle cx="{:.1f}" cy="{:.1f}" r="3" fill="#d00"><title>{}: {}</title></circle>)",
                px, y(f->scores->ssim, ssim_lo, 1.0), HtmlEscape(f->Label()), HtmlEscape(f->why));
        }
    }
    return fmt::format(
        R"(<svg class="plot" width="{0}" height="{1}" viewBox="0 0 {0} {1}" role="img" aria-label="SSIM and PSNR per frame">)"
        R"(<polyline fill="none" stroke="#e08000" stroke-width="1.5" points="{2}"/>)"
        R"(<polyline fill="none" stroke="#1f5fbf" stroke-width="1.5" points="{3}"/>{4})"
        R"(<text x="4" y="14" font-size="11" fill="#1f5fbf">SSIM {5:.4f} .. 1</text>)"
        R"(<text x="{6}" y="14" font-size="11" fill="#e08000" text-anchor="end">PSNR {7:.1f} .. {8:.1f} dB</text>)"
        R"(<text x="{9}" y="{1}" font-size="11" fill="#555" dy="-4">frame index 0 .. {10}</text></svg>)",
        kW, kH, psnr_line, ssim_line, marks, ssim_lo, kW - 4, psnr_lo, psnr_hi, kW / 2 - 50, last);
}

}  // namespace

struct HtmlReport::Impl {
    fs::path dir, stage;
    bool finished = false;
    // Per entry, the frames whose pictures are staged, by index.
    std::map<int, std::map<int, Badness>> kept;

    ~Impl() {
        std::error_code ec;
        if (!finished) fs::remove_all(stage, ec);
    }

    // Writes a picture into the staging folder; a failure is the report folder's (the staging
    // folder's name means nothing to the user, and it is removed).
    core::Expected<void> WritePicture(const std::string& path, const core::Image& image) const {
        auto written = io::WriteImage(path, image.view());
        if (!written) {
            return core::Error(
                core::ErrorKind::kOutput, core::FileLoc{dir.string(), 0, 0},
                fmt::format("cannot write the report's pictures: {}", written.error().message()));
        }
        return {};
    }

    core::Expected<void> Keep(int entry, const FrameResult& f, const core::Image& a,
                              const core::Image& b) {
        std::map<int, Badness>& frames = kept[entry];
        const Badness bad = BadnessOf(f);
        if (static_cast<int>(frames.size()) >= kFramesShown) {
            auto least = std::min_element(frames.begin(), frames.end(),
                                          [](auto& x, auto& y) { return x.second < y.second; });
            if (!(least->second < bad)) return {};
            for (const char* what : {".a.png", ".b.png", ".diff.png"}) {
                std::error_code ec;
                fs::remove(stage / (FrameStem(entry, least->first) + what), ec);
            }
            frames.erase(least);
        }
        std::error_code ec;
        fs::create_directories(stage / fmt::format("e{}", entry), ec);
        const std::string stem = (stage / FrameStem(entry, f.index)).string();
        MOCAP_TRY(WritePicture(stem + ".a.png", a));
        MOCAP_TRY(WritePicture(stem + ".b.png", b));
        MOCAP_TRY(WritePicture(stem + ".diff.png", Difference(a, b)));
        frames[f.index] = bad;
        return {};
    }

    std::string Page(std::span<const ReportEntry> entries) const;
    std::string EntrySection(int e, const ReportEntry& entry) const;
    std::string FrameCard(int e, const FrameResult& f) const;
};

std::string HtmlReport::Impl::FrameCard(int e, const FrameResult& f) const {
    const std::string stem = "frames/" + FrameStem(e, f.index);
    std::string html = fmt::format(
        R"(<div class="frame" id="e{}-f{}"><h3 class="{}">{} &mdash; {}</h3><p>{}</p>)", e, f.index,
        StatusClass(f.status), HtmlEscape(f.Label()), StatusName(f.status), HtmlEscape(f.why));
    html += fmt::format(
        R"(<div class="trio"><figure><img src="{0}.a.png" alt="A"><figcaption>expected (A){1}</figcaption></figure>)"
        R"(<figure><img src="{0}.b.png" alt="B"><figcaption>actual (B){2}</figcaption></figure>)"
        R"(<figure><img src="{0}.diff.png" alt="difference"><figcaption>|A &minus; B| &times; {3:g}</figcaption></figure></div>)",
        stem, f.a.file.empty() ? "" : ": " + HtmlEscape(f.a.file),
        f.b.file.empty() ? "" : ": " + HtmlEscape(f.b.file), kDiffGain);
    html += fmt::format(
        R"(<div class="stack"><img class="under" src="{0}.b.png" alt="B"><img class="over" src="{0}.a.png" alt="A"><div class="line"></div></div>)"
        R"(<div class="controls">A left of the line, B right: <input type="range" min="0" max="100" value="50" aria-label="slider"> <label><input type="checkbox"> blink A and B</label></div></div>)",
        stem);
    return html;
}

std::string HtmlReport::Impl::EntrySection(int e, const ReportEntry& entry) const {
    const Comparison& c = entry.comparison;
    const ScoreSummary s = Summarise(c);
    std::string html =
        fmt::format(R"(<section id="e{}"><h2 class="{}">{} &mdash; {}</h2>)", e,
                    StatusClass(c.status), HtmlEscape(entry.name), Verdict(c.status));
    html += "<table class=\"facts\">";
    html += fmt::format("<tr><th>A</th><td>{} ({})</td></tr><tr><th>B</th><td>{} ({})</td></tr>",
                        HtmlEscape(c.a.text), InputKindName(c.a.kind), HtmlEscape(c.b.text),
                        InputKindName(c.b.kind));
    std::string counts;
    for (FrameStatus st :
         {FrameStatus::kPass, FrameStatus::kWarn, FrameStatus::kFail, FrameStatus::kTime,
          FrameStatus::kMissing, FrameStatus::kExtra, FrameStatus::kSize}) {
        if (const int n = c.Count(st)) counts += fmt::format("{} {} &middot; ", n, StatusName(st));
    }
    if (counts.size() > 10) counts.resize(counts.size() - 10);
    html += fmt::format("<tr><th>frames</th><td>{}: {}</td></tr>", c.frames.size(), counts);
    if (s.ssim_scored > 0) {
        html += fmt::format("<tr><th>SSIM</th><td>mean {}, lowest {} ({})</td></tr>",
                            Fixed(s.ssim_mean, 6), Fixed(s.ssim_low, 6),
                            HtmlEscape(c.frames[s.ssim_low_frame].Label()));
    }
    if (s.scored > 0) {
        html += fmt::format(
            "<tr><th>PSNR</th><td>overall {} dB (from the mean MSE), lowest {} dB ({})</td></tr>",
            Fixed(s.psnr_overall_db, 2), Fixed(s.psnr_low_db, 2),
            HtmlEscape(c.frames[s.psnr_low_frame].Label()));
    }
    const io::CompareThresholds& t = c.options.pixels;
    html += fmt::format(
        "<tr><th>thresholds</th><td>fail {:g} ({:g}% of pixels, none over {:g}); warn {:g} ({:g}%, "
        "none over {:g}){}{}</td></tr></table>",
        t.fail, t.fail_percent, t.hard_fail, t.warn, t.warn_percent, t.hard_warn,
        c.options.min_ssim ? fmt::format("; SSIM at least {:g}", *c.options.min_ssim) : "",
        c.options.min_psnr_db ? fmt::format("; PSNR at least {:g} dB", *c.options.min_psnr_db)
                              : "");
    if (!entry.note.empty() && c.status != FrameStatus::kPass) {
        html += fmt::format(R"(<p class="note">{}</p>)", HtmlEscape(entry.note));
    }
    html += Plot(c);
    std::vector<const FrameResult*> bad;
    for (const FrameResult& f : c.frames) {
        if (f.status != FrameStatus::kPass) bad.push_back(&f);
    }
    std::stable_sort(bad.begin(), bad.end(), [](const FrameResult* x, const FrameResult* y) {
        return BadnessOf(*y) < BadnessOf(*x);
    });
    if (bad.empty()) return html + "<p class=\"pass\">Every frame passes.</p></section>";
    const auto kept_here = kept.find(e);
    auto has_pictures = [&](int index) {
        return kept_here != kept.end() && kept_here->second.count(index) > 0;
    };
    html +=
        "<h3>Frames that do not pass, worst first</h3><table class=\"worst\"><tr><th>frame</th>"
        "<th>status</th><th>SSIM</th><th>PSNR dB</th><th>why</th></tr>";
    for (const FrameResult* f : bad) {
        const std::string label =
            has_pictures(f->index)
                ? fmt::format(R"(<a href="#e{}-f{}">{}</a>)", e, f->index, HtmlEscape(f->Label()))
                : HtmlEscape(f->Label());
        html += fmt::format(
            R"(<tr><td>{}</td><td class="{}">{}</td><td class="num">{}</td><td class="num">{}</td><td>{}</td></tr>)",
            label, StatusClass(f->status), StatusName(f->status),
            f->scores ? Fixed(f->scores->ssim, 6) : "",
            f->scores ? Fixed(f->scores->psnr_db, 2) : "", HtmlEscape(f->why));
    }
    html += "</table>";
    for (const FrameResult* f : bad) {
        if (has_pictures(f->index)) html += FrameCard(e, *f);
    }
    return html + "</section>";
}

std::string HtmlReport::Impl::Page(std::span<const ReportEntry> entries) const {
    FrameStatus worst = FrameStatus::kPass;
    for (const ReportEntry& e : entries) worst = std::max(worst, e.comparison.status);
    std::vector<int> order(entries.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
        return entries[y].comparison.status < entries[x].comparison.status;
    });
    std::string html = fmt::format(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">{4}<title>{0}: "
        "comparison "
        "report</title><style>{1}</style></head>\n<body data-status=\"{2}\"><h1 "
        "class=\"{3}\">{0}</h1>",
        Verdict(worst), kStyle, StatusName(worst), StatusClass(worst), kGenerator);
    html +=
        "<table class=\"entries\"><tr><th>comparison</th><th>result</th><th>frames</th>"
        "<th>not passing</th><th>lowest SSIM</th><th>lowest PSNR dB</th></tr>";
    for (const int e : order) {
        const Comparison& c = entries[e].comparison;
        const ScoreSummary s = Summarise(c);
        html += fmt::format(
            R"(<tr><td><a href="#e{}">{}</a></td><td class="{}">{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td><td class="num">{}</td></tr>)",
            e, HtmlEscape(entries[e].name), StatusClass(c.status), Verdict(c.status),
            c.frames.size(), static_cast<int>(c.frames.size()) - c.Count(FrameStatus::kPass),
            s.ssim_scored ? Fixed(s.ssim_low, 6) : "", s.scored ? Fixed(s.psnr_low_db, 2) : "");
    }
    html += "</table>\n";
    for (const int e : order) html += EntrySection(e, entries[e]) + "\n";
    return html + fmt::format("<script>{}</script></body></html>\n", kScript);
}

HtmlReport::HtmlReport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
HtmlReport::~HtmlReport() = default;

core::Expected<std::unique_ptr<HtmlReport>> HtmlReport::Begin(const std::string& dir,
                                                              std::span<const std::string> inputs) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir, 0, 0},
                           "is not a folder (expected a folder for the HTML report)");
    }
    MOCAP_TRY(CheckReportFolder(dir));
    // What the report replaces: its page and its pictures' folder.
    const std::string page = (fs::path(dir) / "index.html").string();
    const std::string frames = (fs::path(dir) / "frames").string();
    for (const std::string& input : inputs) {
        if (core::IsWithin(input, frames) || core::IsWithin(page, input) ||
            core::IsWithin(input, page)) {
            return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir, 0, 0},
                               fmt::format("the report would replace the input '{}' (expected "
                                           "a report folder that holds no input)",
                                           input));
        }
    }
    fs::create_directories(dir, ec);
    if (ec) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir, 0, 0},
                           fmt::format("cannot make the report's folder: {}", ec.message()));
    }
    auto impl = std::make_unique<Impl>();
    impl->dir = dir;
    impl->stage = impl->dir / fmt::format(".frames.tmp-{}", getpid());
    fs::remove_all(impl->stage, ec);
    fs::create_directory(impl->stage, ec);
    if (ec) {
        return core::Error(core::ErrorKind::kOutput, core::FileLoc{dir, 0, 0},
                           fmt::format("cannot write in the report's folder: {}", ec.message()));
    }
    return std::unique_ptr<HtmlReport>(new HtmlReport(std::move(impl)));
}

DifferingFrame HtmlReport::Keeper(int entry) {
    return [this, entry](const FrameResult& f, const core::Image& a, const core::Image& b) {
        return impl_->Keep(entry, f, a, b);
    };
}

core::Expected<void> HtmlReport::Finish(std::span<const ReportEntry> entries) {
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile page,
                           core::OutputFile::Create((impl_->dir / "index.html").string()));
    page.Write(impl_->Page(entries));
    MOCAP_TRY(page.Flush());
    std::error_code ec;
    const fs::path frames = impl_->dir / "frames";
    fs::remove_all(frames, ec);
    fs::rename(impl_->stage, frames, ec);
    if (ec) {
        return core::Error(
            core::ErrorKind::kOutput, core::FileLoc{frames.string(), 0, 0},
            fmt::format("cannot put the report's pictures in place: {}", ec.message()));
    }
    impl_->finished = true;
    return page.Commit();
}

}  // namespace mocap::compare
