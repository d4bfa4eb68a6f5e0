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

#include "spec/manifest_reader.h"

namespace mocap::batch {
namespace fs = std::filesystem;
namespace {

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

// The motion files under `dir` by folder, and each folder's ASF files; sorted by path bytes.
struct Tree {
    std::map<fs::path, std::vector<fs::path>> motions;  // folder -> .amc and .bvh files
    std::map<fs::path, std::vector<fs::path>> skeletons;
};

core::Expected<Tree> Scan(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{dir, 0, 0},
                           "not a folder (expected a folder of clips: .asf with .amc, or .bvh)");
    }
    Tree tree;
    fs::recursive_directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        const std::string ext = LowerExtension(it->path());
        if (ext == ".amc" || ext == ".bvh") tree.motions[it->path().parent_path()].push_back(*it);
        if (ext == ".asf") tree.skeletons[it->path().parent_path()].push_back(*it);
    }
    if (ec) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{dir, 0, 0},
                           fmt::format("cannot list the folder: {}", ec.message()));
    }
    for (auto* group : {&tree.motions, &tree.skeletons}) {
        for (auto& [folder, files] : *group) std::sort(files.begin(), files.end());
    }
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
        clip.name = clip.error ? fmt::format("clip at line {}", row.loc.line)
                               : RelativeName(clip.spec.output.path, base);
        list.clips.push_back(std::move(clip));
    }
    return list;
}

core::Expected<ClipList> ClipsFromDirectory(const std::string& dir, const std::string& output_dir,
                                            const std::string& extension) {
    MOCAP_ASSIGN_OR_RETURN(const Tree tree, Scan(dir));
    ClipList list;
    list.title = fs::path(dir).lexically_normal().filename().string();
    if (list.title.empty())
        list.title = fs::path(dir).lexically_normal().parent_path().filename().string();
    for (const auto& [folder, motions] : tree.motions) {
        for (const fs::path& motion : motions) {
            list.clips.push_back(DirectoryClip(motion, tree, dir, output_dir, extension));
        }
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

void RefuseSharedOutputs(std::vector<BatchClip>* clips) {
    std::map<std::string, std::string> owner;  // normalised output -> the clip writing it
    for (BatchClip& clip : *clips) {
        if (clip.error) continue;
        const std::string key = fs::path(clip.spec.output.path).lexically_normal().string();
        const auto [it, fresh] = owner.emplace(key, clip.name);
        if (fresh) continue;
        clip.error = core::Error(core::ErrorKind::kUsage,
                                 fmt::format("output '{}' is also {}'s (expected one output per "
                                             "clip)",
                                             clip.spec.output.path, it->second));
    }
}

}  // namespace mocap::batch
