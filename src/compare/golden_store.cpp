// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/golden_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/file_io.h"
#include "io/image_file.h"
#include "spec/toml_spec_reader.h"

namespace mocap::compare {
namespace {

namespace fs = std::filesystem;

constexpr const char* kIndexFile = "goldens.toml";
constexpr std::uint64_t kMaxIndexBytes = std::uint64_t{16} << 20;

// A threshold's key in goldens.toml (compare's flag without the dashes), its member, its range.
struct ThresholdKey {
    const char* key;
    std::optional<double> ThresholdSettings::*member;
    double low, high;
};
constexpr ThresholdKey kThresholdKeys[] = {
    {"fail", &ThresholdSettings::fail, 0, 1},
    {"failpercent", &ThresholdSettings::fail_percent, 0, 100},
    {"hardfail", &ThresholdSettings::hard_fail, 0, 1},
    {"warn", &ThresholdSettings::warn, 0, 1},
    {"warnpercent", &ThresholdSettings::warn_percent, 0, 100},
    {"hardwarn", &ThresholdSettings::hard_warn, 0, 1},
    {"min_ssim", &ThresholdSettings::min_ssim, 0, 1},
    {"min_psnr", &ThresholdSettings::min_psnr_db, 0, 1000},
};

// Reads a table of goldens.toml: every key must be one of the expected ones.
class IndexReader {
  public:
    explicit IndexReader(std::string path) : path_(std::move(path)) {}

    core::Error At(const toml::node& node, const std::string& what) const {
        return core::Error(core::ErrorKind::kInput,
                           core::FileLoc{path_, static_cast<int>(node.source().begin.line),
                                         static_cast<int>(node.source().begin.column)},
                           what);
    }

    core::Expected<const toml::table*> Table(const toml::node& node,
                                             const std::string& what) const {
        if (const toml::table* t = node.as_table()) return t;
        return At(node, fmt::format("{} is not a table (expected [{}])", what, what));
    }

    core::Expected<ThresholdSettings> Thresholds(const toml::table& table,
                                                 const std::string& where) const {
        ThresholdSettings s;
        for (const auto& [key, node] : table) {
            const ThresholdKey* k = Find(key.str());
            if (!k) {
                return At(node, fmt::format("unknown key '{}' in [{}] (expected fail, failpercent, "
                                            "hardfail, warn, warnpercent, hardwarn, min_ssim or "
                                            "min_psnr)",
                                            key.str(), where));
            }
            const std::optional<double> v = node.value<double>();
            if (!v || !(*v >= k->low && *v <= k->high)) {
                return At(node, fmt::format("[{}] {} is not a number from {:g} to {:g}", where,
                                            key.str(), k->low, k->high));
            }
            s.*(k->member) = *v;
        }
        return s;
    }

    core::Expected<GoldenConfig> Golden(const toml::table& table, const std::string& where) const {
        GoldenConfig config;
        GoldenRecord record;
        bool recorded = false;
        for (const auto& [key, node] : table) {
            const std::string k(key.str());
            if (k == "thresholds") {
                MOCAP_ASSIGN_OR_RETURN(const toml::table* t, Table(node, where + ".thresholds"));
                MOCAP_ASSIGN_OR_RETURN(config.thresholds, Thresholds(*t, where + ".thresholds"));
            } else if (k == "frames") {
                const std::optional<std::int64_t> n = node.value<std::int64_t>();
                if (!n || *n < 0 || *n > 100000000) {
                    return At(node, fmt::format("[{}] frames is not a count of frames", where));
                }
                record.frames = static_cast<int>(*n);
                recorded = true;
            } else if (std::string* text = RecordText(&record, k)) {
                const std::optional<std::string> v = node.value<std::string>();
                if (!v) return At(node, fmt::format("[{}] {} is not a string", where, k));
                *text = *v;
                recorded = true;
            } else {
                return At(node, fmt::format("unknown key '{}' in [{}] (expected thresholds, "
                                            "frames, renderer, gl_version, tool or updated)",
                                            k, where));
            }
        }
        if (recorded) config.record = record;
        return config;
    }

  private:
    static const ThresholdKey* Find(std::string_view key) {
        for (const ThresholdKey& k : kThresholdKeys) {
            if (key == k.key) return &k;
        }
        return nullptr;
    }
    static std::string* RecordText(GoldenRecord* r, const std::string& key) {
        if (key == "renderer") return &r->renderer;
        if (key == "gl_version") return &r->gl_version;
        if (key == "tool") return &r->tool;
        if (key == "updated") return &r->updated;
        return nullptr;
    }
    std::string path_;
};

// "key = value" lines of the thresholds set (the shortest decimals that read back the same).
std::string ThresholdLines(const ThresholdSettings& s) {
    std::string lines;
    for (const ThresholdKey& k : kThresholdKeys) {
        if (s.*(k.member)) lines += fmt::format("{} = {}\n", k.key, *(s.*(k.member)));
    }
    return lines;
}

// A TOML string (toml++ quotes and escapes it).
std::string Quoted(const std::string& text) {
    std::ostringstream out;
    out << toml::value<std::string>(text);
    return out.str();
}

std::string IndexPath(const std::string& dir) { return (fs::path(dir) / kIndexFile).string(); }

core::Error OutputError(const std::string& path, const std::string& what) {
    return core::Error(core::ErrorKind::kOutput, core::FileLoc{path, 0, 0}, what);
}

bool SameBytes(const std::string& a, const std::string& b) {
    std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
    if (!fa || !fb) return false;
    return std::equal(std::istreambuf_iterator<char>(fa), std::istreambuf_iterator<char>(),
                      std::istreambuf_iterator<char>(fb), std::istreambuf_iterator<char>());
}

// Where frame `number` of golden `name` lies.
std::string TargetOf(const std::string& dir, const std::string& name, bool single, int number) {
    return single ? GoldenPath(dir, name, true)
                  : io::FramePattern::Parse(GoldenPath(dir, name, false))->Path(number);
}

// Moves the rendered files in place of the golden's; returns how many changed.
core::Expected<int> MoveFrames(const std::string& dir, const std::string& name,
                               const CompareInput& old_files, const CompareInput& rendered) {
    const bool single = rendered.kind == InputKind::kImage;
    const fs::path folder = fs::path(GoldenPath(dir, name, single)).parent_path();
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec)
        return OutputError(folder.string(),
                           fmt::format("cannot make the folder: {}", ec.message()));
    std::vector<std::string> kept;
    int changed = 0;
    for (const FrameFile& f : rendered.files) {
        const std::string target = TargetOf(dir, name, single, f.number);
        if (!SameBytes(f.path, target)) ++changed;
        fs::rename(f.path, target, ec);
        if (ec)
            return OutputError(target,
                               fmt::format("cannot put the golden in place: {}", ec.message()));
        kept.push_back(target);
    }
    for (const FrameFile& f : old_files.files) {
        if (std::find(kept.begin(), kept.end(), f.path) != kept.end()) continue;
        ++changed;  // a frame the golden no longer has
        fs::remove(f.path, ec);
    }
    return changed;
}

}  // namespace

ThresholdSettings ThresholdSettings::Over(const ThresholdSettings& base) const {
    ThresholdSettings s = *this;
    for (const ThresholdKey& k : kThresholdKeys) {
        if (!(s.*(k.member))) s.*(k.member) = base.*(k.member);
    }
    return s;
}

CompareOptions ThresholdSettings::Resolve() const {
    CompareOptions o;
    o.pixels.fail = fail.value_or(0.004);
    o.pixels.fail_percent = fail_percent.value_or(0.0);
    o.pixels.hard_fail = hard_fail.value_or(1.0);
    o.pixels.warn = warn.value_or(o.pixels.fail);
    o.pixels.warn_percent = warn_percent.value_or(o.pixels.fail_percent);
    o.pixels.hard_warn = hard_warn.value_or(o.pixels.hard_fail);
    o.min_ssim = min_ssim;
    o.min_psnr_db = min_psnr_db;
    return o;
}

ThresholdSettings GoldenIndex::For(const std::string& name) const {
    const auto it = goldens.find(name);
    return it == goldens.end() ? thresholds : it->second.thresholds.Over(thresholds);
}

core::Expected<GoldenIndex> ReadGoldenIndex(const std::string& dir) {
    const std::string path = IndexPath(dir);
    GoldenIndex index;
    std::error_code ec;
    if (!fs::exists(path, ec)) return index;
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path, kMaxIndexBytes));
    MOCAP_ASSIGN_OR_RETURN(const toml::table root, spec::ParseToml(text, path));
    const IndexReader reader(path);
    for (const auto& [key, node] : root) {
        const std::string k(key.str());
        if (k == "thresholds") {
            MOCAP_ASSIGN_OR_RETURN(const toml::table* t, reader.Table(node, k));
            MOCAP_ASSIGN_OR_RETURN(index.thresholds, reader.Thresholds(*t, k));
        } else if (k == "goldens") {
            MOCAP_ASSIGN_OR_RETURN(const toml::table* goldens, reader.Table(node, k));
            for (const auto& [name, golden] : *goldens) {
                const std::string where = fmt::format("goldens.\"{}\"", name.str());
                MOCAP_ASSIGN_OR_RETURN(const toml::table* t, reader.Table(golden, where));
                MOCAP_ASSIGN_OR_RETURN(index.goldens[std::string(name.str())],
                                       reader.Golden(*t, where));
            }
        } else {
            return reader.At(node, fmt::format("unknown key '{}' (expected [thresholds] or "
                                               "[goldens.NAME])",
                                               k));
        }
    }
    return index;
}

std::string GoldenIndexText(const GoldenIndex& index) {
    std::string text =
        "# mocap-render goldens. [thresholds] (and a golden's own [goldens.\"NAME\".thresholds])\n"
        "# are yours to edit; `mocap-render golden update` writes the rest and keeps them.\n\n"
        "[thresholds]\n" +
        ThresholdLines(index.thresholds);
    for (const auto& [name, config] : index.goldens) {
        // CheckGoldenName keeps quotes, backslashes and control characters out of names.
        text += fmt::format("\n[goldens.\"{}\"]\n", name);
        if (config.record) {
            const GoldenRecord& r = *config.record;
            text += fmt::format(
                "frames = {}\nrenderer = {}\ngl_version = {}\ntool = {}\nupdated = {}\n", r.frames,
                Quoted(r.renderer), Quoted(r.gl_version), Quoted(r.tool), Quoted(r.updated));
        }
        const std::string own = ThresholdLines(config.thresholds);
        if (!own.empty()) text += fmt::format("[goldens.\"{}\".thresholds]\n{}", name, own);
    }
    return text;
}

core::Expected<void> CheckGoldenName(const std::string& name) {
    const auto bad = [&](const char* why) {
        return core::Error(core::ErrorKind::kUsage,
                           fmt::format("golden name '{}' {} (expected a relative path of plain "
                                       "names, such as walk or clips/walk)",
                                       name, why));
    };
    if (name.empty()) return bad("is empty");
    if (std::any_of(name.begin(), name.end(), [](char ch) {
            return static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f ||
                   std::string_view("%#\"\\").find(ch) != std::string_view::npos;
        })) {
        return bad("holds % # \" \\ or a control character");
    }
    if (name.front() == '/') return bad("is absolute");
    if (name.back() == '/' || name.find("//") != std::string::npos) {
        return bad("has an empty, . or .. part");
    }
    for (const fs::path& part : fs::path(name)) {
        if (part == ".." || part == "." || part.empty()) return bad("has an empty, . or .. part");
    }
    // "walk.0021" would be frame 21 of golden "walk".
    const std::size_t dot = name.find_last_of('.');
    if (dot != std::string::npos && dot + 1 < name.size() &&
        name.find('/', dot) == std::string::npos &&
        std::all_of(name.begin() + dot + 1, name.end(),
                    [](char ch) { return ch >= '0' && ch <= '9'; })) {
        return bad("ends in .DIGITS, as another golden's frames do");
    }
    return {};
}

std::string GoldenPath(const std::string& dir, const std::string& name, bool single) {
    return (fs::path(dir) / (name + (single ? ".png" : ".%04d.png"))).string();
}

core::Expected<CompareInput> GoldenInput(const std::string& dir, const std::string& name) {
    std::error_code ec;
    const std::string image = GoldenPath(dir, name, true);
    if (fs::exists(image, ec)) return ResolveCompareInput(image);
    const std::string pattern = GoldenPath(dir, name, false);
    if (fs::is_directory(fs::path(pattern).parent_path(), ec)) {
        auto sequence = ResolveCompareInput(pattern);
        if (sequence) return sequence;
    }
    CompareInput none;  // no golden yet
    none.text = pattern;
    none.kind = InputKind::kSequence;
    return none;
}

core::Expected<GoldenLock> GoldenLock::Acquire(const std::string& dir) {
    const std::string& path = dir;
    GoldenLock lock;
    lock.fd_ = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (lock.fd_ < 0) {
        return OutputError(path, fmt::format("cannot open the folder: {}", std::strerror(errno)));
    }
    while (::flock(lock.fd_, LOCK_EX) != 0) {
        if (errno != EINTR) {
            return OutputError(path, fmt::format("cannot lock: {}", std::strerror(errno)));
        }
    }
    return lock;
}

GoldenLock::GoldenLock(GoldenLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

GoldenLock::~GoldenLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
}

core::Expected<void> CheckReplaceable(const std::string& dir, const std::string& name,
                                      const CompareInput& rendered) {
    MOCAP_ASSIGN_OR_RETURN(const CompareInput old_files, GoldenInput(dir, name));
    for (const FrameFile& f : old_files.files) {
        // A FIFO or device is never read (to compare bytes) or replaced.
        MOCAP_TRY(core::CheckInputFile(f.path, "an image file"));
    }
    const bool single = rendered.kind == InputKind::kImage;
    for (const FrameFile& f : rendered.files) {
        const std::string target = TargetOf(dir, name, single, f.number);
        std::error_code ec;
        if (fs::exists(fs::symlink_status(target, ec))) {
            MOCAP_TRY(core::CheckInputFile(target, "an image file"));
        }
    }
    return {};
}

core::Expected<int> ReplaceGolden(const std::string& dir, const std::string& name,
                                  const CompareInput& rendered, const GoldenRecord& record,
                                  const ThresholdSettings& own) {
    MOCAP_ASSIGN_OR_RETURN(const GoldenLock lock, GoldenLock::Acquire(dir));
    // Read under the lock: another update may have recorded its golden since.
    MOCAP_ASSIGN_OR_RETURN(GoldenIndex index, ReadGoldenIndex(dir));
    MOCAP_TRY(CheckReplaceable(dir, name, rendered));
    MOCAP_ASSIGN_OR_RETURN(const CompareInput old_files, GoldenInput(dir, name));
    MOCAP_ASSIGN_OR_RETURN(const int changed, MoveFrames(dir, name, old_files, rendered));
    GoldenConfig& config = index.goldens[name];
    const bool same_maker = config.record && config.record->frames == record.frames &&
                            config.record->renderer == record.renderer &&
                            config.record->gl_version == record.gl_version &&
                            config.record->tool == record.tool;
    if (changed > 0 || !same_maker) config.record = record;  // else keep when it was made
    config.thresholds = own.Over(config.thresholds);
    MOCAP_ASSIGN_OR_RETURN(core::OutputFile file, core::OutputFile::Create(IndexPath(dir)));
    file.Write(GoldenIndexText(index));
    MOCAP_TRY(file.Commit());
    return changed;
}

}  // namespace mocap::compare
