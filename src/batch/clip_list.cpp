// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "batch/clip_list.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>

#include "batch/clip_record.h"
#include "spec/manifest_reader.h"
#include "video/muxer.h"

namespace mocap::batch {
namespace fs = std::filesystem;
namespace {

// NAME.poster.png beside NAME.mp4. '%' and '#' in NAME become '_': an image name holding them
// would be read as a frame pattern.
std::string Beside(const std::string& video, std::string_view suffix) {
    const fs::path path(video);
    std::string stem = path.stem().string();
    std::replace(stem.begin(), stem.end(), '%', '_');
    std::replace(stem.begin(), stem.end(), '#', '_');
    return (path.parent_path() / stem).string() + std::string(suffix);
}

std::string LowerExtension(const fs::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string RelativeName(const std::string& path, const fs::path& base) {
    std::error_code ec;
    const fs::path relative = fs::relative(path, base, ec);
    return ec || relative.empty() || *relative.begin() == ".." ? path : relative.string();
}

// The motion files under `dir` in byte order of their paths, each folder's ASF files, and the
// folders that could not be read.
struct Tree {
    std::vector<fs::path> motions;                             // .amc and .bvh files
    std::map<fs::path, std::vector<fs::path>> skeletons;       // folder -> its .asf files, sorted
    std::vector<std::pair<fs::path, std::string>> unreadable;  // folder, why
};

// Adds `folder`'s files to `tree` and recurses into its folders (links to folders are not
// followed: no loops). Any entry that is not a folder counts by its extension (a FIFO named
// x.amc is a clip that fails as the parser refuses it, not one silently left out).
void ScanFolder(const fs::path& folder, Tree* tree) {
    std::error_code ec;
    fs::directory_iterator it(folder, ec);
    for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
        std::error_code kind_ec;
        if (it->is_directory(kind_ec) && !it->is_symlink(kind_ec)) {
            ScanFolder(it->path(), tree);
            continue;
        }
        if (it->is_directory(kind_ec)) continue;  // a link to a folder
        const std::string ext = LowerExtension(it->path());
        if (ext == ".amc" || ext == ".bvh") tree->motions.push_back(it->path());
        if (ext == ".asf") tree->skeletons[folder].push_back(it->path());
    }
    if (ec) tree->unreadable.emplace_back(folder, ec.message());
}

core::Expected<Tree> Scan(const std::string& dir) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{dir, 0, 0},
                           "no such file or folder (expected a manifest .toml or a folder of "
                           "clips)");
    }
    if (!fs::is_directory(dir, ec)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{dir, 0, 0},
                           "not a folder (expected a folder of clips: .asf with .amc, or .bvh)");
    }
    Tree tree;
    ScanFolder(dir, &tree);
    auto by_bytes = [](const fs::path& a, const fs::path& b) { return a.native() < b.native(); };
    std::sort(tree.motions.begin(), tree.motions.end(), by_bytes);
    for (auto& [folder, files] : tree.skeletons) std::sort(files.begin(), files.end(), by_bytes);
    return tree;
}

// The ASF for `amc` among its folder's `asfs` (see ClipsFromDirectory).
core::Expected<fs::path> PairedSkeleton(const fs::path& amc, const std::vector<fs::path>& asfs) {
    if (asfs.size() == 1) return asfs.front();
    const std::string stem = amc.stem().string();
    std::vector<fs::path> best;
    std::size_t best_length = 0;
    for (const fs::path& asf : asfs) {
        const std::string prefix = asf.stem().string();
        if (stem.compare(0, prefix.size(), prefix) != 0 || prefix.size() < best_length) continue;
        if (prefix.size() > best_length) best.clear();
        best_length = prefix.size();
        best.push_back(asf);
    }
    if (best.size() == 1) return best.front();
    std::vector<std::string> names;
    for (const fs::path& asf : asfs) names.push_back(asf.filename().string());
    const std::string folder = amc.parent_path().string();
    if (asfs.empty()) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{folder, 0, 0},
                           fmt::format("no .asf skeleton in the folder of {} (expected one "
                                       "beside the .amc files)",
                                       amc.filename().string()));
    }
    return core::Error(core::ErrorKind::kInput, core::FileLoc{folder, 0, 0},
                       fmt::format("the folder has {} skeletons ({}) and none is named as the "
                                   "start of {} (expected one .asf, or one whose name "
                                   "begins the .amc's)",
                                   asfs.size(), fmt::join(names, ", "), amc.filename().string()));
}

BatchClip DirectoryClip(const fs::path& motion, const Tree& tree, const fs::path& dir,
                        const fs::path& output_dir, const std::string& extension) {
    BatchClip clip;
    const fs::path folder = motion.parent_path();
    const fs::path relative = fs::relative(motion, dir).replace_extension(extension);
    clip.spec.output.path = (output_dir / relative).string();
    clip.name = relative.string();
    spec::ActorSpec& actor = clip.spec.actors.front();
    if (LowerExtension(motion) == ".bvh") {
        actor.skeleton_path = motion.string();
        return clip;
    }
    actor.motion_path = motion.string();
    const auto found = tree.skeletons.find(folder);
    auto asf = PairedSkeleton(
        motion, found == tree.skeletons.end() ? std::vector<fs::path>{} : found->second);
    if (!asf) {
        clip.error = asf.error();
        return clip;
    }
    actor.skeleton_path = asf->string();
    return clip;
}

}  // namespace

core::Expected<ClipList> ClipsFromManifest(const std::string& path,
                                           const std::optional<std::string>& output_dir) {
    MOCAP_ASSIGN_OR_RETURN(spec::Manifest manifest, spec::ReadManifestFile(path, output_dir));
    ClipList list;
    list.title = manifest.title.empty() ? fs::path(path).stem().string() : manifest.title;
    const fs::path base = output_dir ? fs::path(*output_dir) : fs::path(path).parent_path();
    for (spec::ManifestClip& row : manifest.clips) {
        BatchClip clip;
        clip.error = std::move(row.error);
        clip.spec = std::move(row.spec);
        clip.given = std::move(row.given);
        clip.asked = std::move(row.settings_text);
        clip.name = !clip.error                ? RelativeName(clip.spec.output.path, base)
                    : !row.output_hint.empty() ? row.output_hint
                                               : fmt::format("clip at line {}", row.loc.line);
        list.clips.push_back(std::move(clip));
    }
    return list;
}

core::Expected<ClipList> ClipsFromDirectory(const std::string& dir, const std::string& output_dir,
                                            const std::string& extension) {
    MOCAP_ASSIGN_OR_RETURN(const Tree tree, Scan(dir));
    ClipList list;
    list.title = fs::path(dir).lexically_normal().filename().string();
    if (list.title.empty()) {
        list.title = fs::path(dir).lexically_normal().parent_path().filename().string();
    }
    for (const fs::path& motion : tree.motions) {
        list.clips.push_back(DirectoryClip(motion, tree, dir, output_dir, extension));
    }
    // A folder that cannot be read fails as a clip would: the batch says so and exits 7.
    for (const auto& [folder, why] : tree.unreadable) {
        BatchClip clip;
        clip.name = fs::relative(folder, dir).string() + "/";
        clip.error =
            core::Error(core::ErrorKind::kInput, core::FileLoc{folder.string(), 0, 0},
                        fmt::format("cannot read the folder: {} (its clips are left out)", why));
        list.clips.push_back(std::move(clip));
    }
    return list;
}

std::vector<BatchClip> ShardOf(std::vector<BatchClip> clips, const spec::Chunk& shard) {
    std::vector<BatchClip> mine;
    for (std::size_t i = shard.index - 1; i < clips.size(); i += shard.count) {
        mine.push_back(std::move(clips[i]));
    }
    return mine;
}

std::string PosterPath(const std::string& video) { return Beside(video, ".poster.png"); }
std::string SheetPath(const std::string& video) { return Beside(video, ".sheet.png"); }

std::vector<std::string> ClipFiles(const spec::RenderSpec& spec) {
    const std::string& output = spec.output.path;
    if (!video::IsVideoPath(output)) return {output, RecordPath(output)};
    return {output, PosterPath(output), SheetPath(output), RecordPath(output)};
}

void RefuseSharedOutputs(std::vector<BatchClip>* clips) {
    std::map<std::string, std::string> owner;  // a normalised file name -> the clip writing it
    for (BatchClip& clip : *clips) {
        if (clip.error) continue;
        std::vector<std::pair<std::string, std::string>> files;  // as named, normalised
        for (const std::string& file : ClipFiles(clip.spec)) {
            files.emplace_back(file, fs::absolute(file).lexically_normal().string());
        }
        for (const auto& [file, key] : files) {
            const auto found = owner.find(key);
            if (found == owner.end()) continue;
            clip.error = core::Error(core::ErrorKind::kUsage,
                                     fmt::format("its file '{}' is also {}'s (expected each clip "
                                                 "to write files of its own)",
                                                 file, found->second));
            break;
        }
        if (clip.error) continue;
        for (const auto& [file, key] : files) owner.emplace(key, clip.name);
    }
}

}  // namespace mocap::batch
