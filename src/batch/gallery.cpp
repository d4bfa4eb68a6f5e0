// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "batch/gallery.h"

#include <fmt/format.h>

#include <cctype>
#include <filesystem>
#include <map>
#include <vector>

#include "core/file_io.h"
#include "core/html.h"

namespace mocap::batch {
namespace fs = std::filesystem;
namespace {

using core::HtmlEscape;

using core::RelativeUrl;

constexpr std::string_view kStyle = R"(
body { font: 14px/1.4 system-ui, sans-serif; margin: 0 24px 48px; color: #222; background: #f6f6f4; }
header { position: sticky; top: 0; background: #f6f6f4; padding: 16px 0 8px; border-bottom: 1px solid #ddd; }
h1 { font-size: 20px; margin: 0 0 8px; }
h2 { font-size: 15px; margin: 24px 0 8px; color: #555; font-family: ui-monospace, monospace; }
input { font: inherit; padding: 4px 8px; width: 320px; }
.grid { display: grid; grid-template-columns: repeat(auto-fill, minmax(260px, 1fr)); gap: 12px; }
figure { margin: 0; background: #fff; border: 1px solid #ddd; border-radius: 6px; overflow: hidden; }
figure img { display: block; width: 100%; height: auto; aspect-ratio: 16 / 9; object-fit: cover; background: #ccc; }
figcaption { padding: 6px 8px 8px; }
figcaption b { font-family: ui-monospace, monospace; font-size: 13px; word-break: break-all; }
.facts { color: #666; font-size: 12px; }
.failed { border-color: #c33; }
.error { padding: 12px 8px; color: #a00; font-size: 12px; word-break: break-word; }
.hidden { display: none; }
)";

constexpr std::string_view kScript = R"(
const box = document.getElementById('filter');
const count = document.getElementById('shown');
function applyFilter() {
  const words = box.value.toLowerCase().split(/\s+/).filter(w => w);
  let shown = 0;
  for (const card of document.querySelectorAll('figure')) {
    const text = card.dataset.text;
    const hit = words.every(w => text.includes(w));
    card.classList.toggle('hidden', !hit);
    if (hit) shown++;
  }
  for (const group of document.querySelectorAll('section')) {
    group.classList.toggle('hidden', !group.querySelector('figure:not(.hidden)'));
  }
  count.textContent = shown;
}
// The filter is in the address (index.html#q=walk), so a filtered view can be linked to.
box.addEventListener('input', () => {
  history.replaceState(null, '', box.value ? '#q=' + encodeURIComponent(box.value) : '#');
  applyFilter();
});
if (location.hash.startsWith('#q=')) {
  box.value = decodeURIComponent(location.hash.slice(3));
  applyFilter();
}
window.addEventListener('load', () => {
  const images = [...document.images];
  const broken = images.filter(i => i.complete && i.naturalWidth === 0);
  document.body.dataset.images = images.length;
  document.body.dataset.broken = broken.length;
});
)";

std::string FactsLine(const ClipFacts& f) {
    std::string line = fmt::format("{} frames, {:.2f} s at {:g} fps, {}x{}", f.frames, f.duration_s,
                                   f.fps, f.width, f.height);
    line += fmt::format(" &middot; {} ({:.2f} s)", HtmlEscape(f.source), f.source_seconds);
    if (!f.warp.empty() && f.warp != "none")
        line += fmt::format(" &middot; warp {}", HtmlEscape(f.warp));
    return line;
}

std::string Card(const GalleryEntry& e, const fs::path& base) {
    const std::string name = fs::path(e.name).filename().string();
    std::string text = e.name + " " + (e.facts ? e.facts->source + " " + e.facts->warp : "");
    if (e.failed) text += " failed";
    for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string html = fmt::format("<figure class=\"clip{}\" data-text=\"{}\">",
                                   e.failed ? " failed" : "", HtmlEscape(text));
    if (!e.failed && !e.poster.empty()) {
        html +=
            fmt::format("<a href=\"{}\"><img src=\"{}\" alt=\"{}\" loading=\"lazy\"></a>",
                        RelativeUrl(e.video, base), RelativeUrl(e.poster, base), HtmlEscape(name));
    }
    html += fmt::format("<figcaption><b>{}</b>", HtmlEscape(name));
    if (e.failed) html += fmt::format("<div class=\"error\">failed: {}</div>", HtmlEscape(e.error));
    if (e.facts) html += fmt::format("<div class=\"facts\">{}</div>", FactsLine(*e.facts));
    if (!e.video.empty()) {
        html += fmt::format(
            "<div><a href=\"{}\">video</a> &middot; <a href=\"{}\">contact "
            "sheet</a></div>",
            RelativeUrl(e.video, base), RelativeUrl(e.sheet, base));
    }
    return html + "</figcaption></figure>\n";
}

}  // namespace

core::Expected<void> WriteGallery(const std::string& out_dir, std::string_view title,
                                  std::span<const GalleryEntry> entries) {
    const fs::path base = fs::absolute(out_dir).lexically_normal();
    std::map<std::string, std::vector<const GalleryEntry*>> groups;  // folder -> its clips
    int failed = 0;
    for (const GalleryEntry& e : entries) {
        groups[fs::path(e.name).parent_path().generic_string()].push_back(&e);
        failed += e.failed ? 1 : 0;
    }
    std::string html = fmt::format(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>{}</title>\n"
        "<meta name=\"viewport\" content=\"width=device-width\">\n<style>{}</style></head>\n"
        "<body>\n<header><h1>{}</h1><input id=\"filter\" type=\"search\" placeholder=\"filter "
        "clips: name, source, warp, failed\"> <span id=\"shown\">{}</span> of {} clips{}"
        "</header>\n",
        HtmlEscape(title), kStyle, HtmlEscape(title), entries.size(), entries.size(),
        failed ? fmt::format(", <b>{} failed</b>", failed) : std::string());
    for (const auto& [folder, clips] : groups) {
        html += fmt::format("<section><h2>{}</h2><div class=\"grid\">\n",
                            HtmlEscape(folder.empty() ? "(top level)" : folder));
        for (const GalleryEntry* e : clips) html += Card(*e, base);
        html += "</div></section>\n";
    }
    html += fmt::format("<script>{}</script>\n</body></html>\n", kScript);
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile file,
                           core::OutputFile::Create((base / "index.html").string()));
    file.Write(html);
    return file.Commit();
}

}  // namespace mocap::batch
