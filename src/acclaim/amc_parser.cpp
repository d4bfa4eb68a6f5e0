// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/amc_parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include "acclaim/tokenizer.h"
#include "core/file_io.h"

namespace mocap::acclaim {
namespace {

using core::Error;
using core::Expected;

std::string DofNames(const std::vector<anim::Channel>& dofs) {
    std::string s;
    for (anim::Channel c : dofs) {
        if (!s.empty()) s += ' ';
        s += anim::ToString(c);
    }
    return s.empty() ? "none" : s;
}

}  // namespace

Expected<anim::RawMotion> ParseAmc(std::string_view text, const std::string& filename,
                                   const anim::RawSkeleton& skeleton) {
    Tokenizer tok(text, filename);
    auto error_at = [&](const Token& t, std::string message) {
        return Error(core::ErrorKind::kInput, tok.Loc(t), std::move(message));
    };

    anim::RawMotion motion;
    motion.angles_in_degrees = skeleton.angles_in_degrees;
    motion.layout = anim::ChannelLayout::Of(skeleton);
    const int row = motion.layout.channels_per_frame;
    // Header lines, kept verbatim: everything before the first line that is not a comment, a
    // keyword or blank.
    for (std::size_t pos = 0; pos < text.size();) {
        std::size_t eol = text.find('\n', pos);
        if (eol == std::string_view::npos) eol = text.size();
        std::string_view line = text.substr(pos, eol - pos);
        while (!line.empty() &&
               (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) {
            line.remove_suffix(1);
        }
        const std::size_t first = line.find_first_not_of(" \t");
        if (first != std::string_view::npos) {
            if (line[first] != '#' && line[first] != ':') break;
            motion.header.emplace_back(line.substr(first));
        }
        pos = eol + 1;
    }

    // File index 0 is the root, i + 1 is skeleton.bones[i].
    const int num_bones = static_cast<int>(skeleton.bones.size()) + 1;
    std::unordered_map<std::string_view, int> index_of;
    index_of.reserve(num_bones * 2);
    index_of.emplace("root", 0);
    for (int i = 1; i < num_bones; ++i) index_of.emplace(skeleton.bones[i - 1].name, i);
    auto dofs_of = [&](int file_index) -> const std::vector<anim::Channel>& {
        return file_index == 0 ? skeleton.root_order : skeleton.bones[file_index - 1].dofs;
    };
    auto name_of = [&](int file_index) -> const std::string& {
        static const std::string kRoot = "root";
        return file_index == 0 ? kRoot : skeleton.bones[file_index - 1].name;
    };

    std::vector<int> seen_in_frame(num_bones, -1);  // last frame index that listed each bone
    int bones_in_frame = 0;
    int bones_in_previous_frame = -1;
    long long expected_number = 0;

    for (;;) {
        Token first = tok.Next();
        if (first.kind == Token::Kind::kNewline) continue;
        if (first.kind == Token::Kind::kEnd) break;
        if (first.kind != Token::Kind::kWord) {
            return error_at(first, fmt::format("unexpected {} (expected a frame number or a bone "
                                               "line)",
                                               Describe(first)));
        }
        if (first.text.front() == ':') {
            if (motion.num_frames > 0) {
                return error_at(first, fmt::format("header keyword {} after the first frame "
                                                   "(expected bone data)",
                                                   Quoted(first.text)));
            }
            if (KeywordIs(first.text, ":degrees")) motion.angles_in_degrees = true;
            if (KeywordIs(first.text, ":radians")) motion.angles_in_degrees = false;
            tok.SkipLine();
            continue;
        }
        long long number = 0;
        if (IsOutOfRangeNumber(first.text, /*integer=*/true)) {
            return error_at(first, fmt::format("frame number {} is out of range (expected 0 to "
                                               "1000000000)",
                                               Quoted(first.text)));
        }
        if (ParseInteger(first.text, &number)) {
            // A frame number line.
            const Token rest = tok.Next();
            if (!rest.ends_line()) {
                return error_at(rest, fmt::format("unexpected {} after frame number {} (expected "
                                                  "end of line)",
                                                  Describe(rest), number));
            }
            if (motion.num_frames == 0) {
                if (number < 0 || number > 1'000'000'000) {
                    return error_at(first, fmt::format("frame number {} is out of range (expected "
                                                       "0 to 1000000000)",
                                                       number));
                }
                motion.first_frame_number = static_cast<int>(number);
            } else if (number != expected_number) {
                return error_at(first, fmt::format("frame number {} out of sequence (expected {})",
                                                   number, expected_number));
            }
            if (motion.num_frames > 0 && bones_in_frame == 0) {
                return error_at(first, fmt::format("frame {} has no bone lines (expected bone "
                                                   "lines after each frame number)",
                                                   expected_number - 1));
            }
            if (motion.num_frames >= kMaxAmcFrames) {
                return error_at(first, fmt::format("more than {} frames (the limit: 10 hours at "
                                                   "120 fps)",
                                                   kMaxAmcFrames));
            }
            const long long frames = motion.num_frames + 1;
            if (frames * row > kMaxAmcValues || frames * num_bones > kMaxAmcBoneFrames) {
                return error_at(
                    first,
                    fmt::format("frame {}: the motion is too large: {} frames of {} bones "
                                "and {} channels (the limits are {} channel values and "
                                "{} bone-frames)",
                                number, frames, num_bones, row, kMaxAmcValues, kMaxAmcBoneFrames));
            }
            expected_number = number + 1;
            if (motion.num_frames > 0) bones_in_previous_frame = bones_in_frame;
            bones_in_frame = 0;
            ++motion.num_frames;
            motion.values.resize(motion.values.size() + row, 0.0);
            continue;
        }
        // A bone line.
        const auto it = index_of.find(first.text);
        if (it == index_of.end()) {
            return error_at(first, fmt::format("unknown bone {} (expected a bone of the skeleton "
                                               "or a frame number)",
                                               Quoted(first.text)));
        }
        if (motion.num_frames == 0) {
            return error_at(first, fmt::format("bone data for {} before the first frame number "
                                               "(expected a frame number line)",
                                               Quoted(first.text)));
        }
        const int bone = it->second;
        const int frame = motion.num_frames - 1;
        if (seen_in_frame[bone] == frame) {
            return error_at(first, fmt::format("bone {} appears twice in frame {}",
                                               Quoted(first.text), expected_number - 1));
        }
        seen_in_frame[bone] = frame;
        ++bones_in_frame;
        if (frame == 0) motion.bone_order.push_back(bone);
        const auto& dofs = dofs_of(bone);
        double* out = motion.values.data() + static_cast<std::size_t>(frame) * row +
                      motion.layout.offsets[bone];
        for (std::size_t c = 0; c < dofs.size(); ++c) {
            const Token v = tok.Next();
            if (v.ends_line()) {
                return error_at(
                    v, fmt::format("bone {} has {} values, expected {} ({})", Quoted(name_of(bone)),
                                   c, dofs.size(), DofNames(dofs)));
            }
            double value = 0;
            if (v.is_word() && IsOutOfRangeNumber(v.text)) {
                return error_at(
                    v, fmt::format("{} {} is {}, out of range (expected a finite "
                                   "number)",
                                   name_of(bone), anim::ToString(dofs[c]), Quoted(v.text)));
            }
            if (!v.is_word() || !ParseNumber(v.text, &value)) {
                return error_at(v,
                                fmt::format("expected a number for {} {}, found {}", name_of(bone),
                                            anim::ToString(dofs[c]), Describe(v)));
            }
            if (!std::isfinite(value)) {
                return error_at(v,
                                fmt::format("{} {} is {} (expected a finite number)", name_of(bone),
                                            anim::ToString(dofs[c]), Quoted(v.text)));
            }
            out[c] = value;
        }
        const Token extra = tok.Next();
        if (!extra.ends_line()) {
            return error_at(extra, fmt::format("bone {} has more than {} values ({}); unexpected "
                                               "{} (expected end of line)",
                                               Quoted(name_of(bone)), dofs.size(), DofNames(dofs),
                                               Describe(extra)));
        }
    }

    const Token end = tok.Next();
    if (motion.num_frames == 0) {
        return Error(core::ErrorKind::kInput, core::FileLoc{filename, 0, 0},
                     "no frames (expected a frame number line followed by bone lines)");
    }
    if (bones_in_frame == 0 || bones_in_frame < bones_in_previous_frame) {
        // Name the first bone the previous frame had and this one lacks.
        std::string missing;
        const int last = motion.num_frames - 1;
        for (int b = 0; b < num_bones && missing.empty(); ++b) {
            if (seen_in_frame[b] == last - 1 || (bones_in_frame == 0 && !dofs_of(b).empty())) {
                missing = name_of(b);
            }
        }
        const long long frame_number = expected_number - 1;
        if (bones_in_frame == 0) {
            return error_at(end, fmt::format("file ends after frame number {} with no bone lines "
                                             "(truncated file? expected bone lines such as {})",
                                             frame_number, Quoted(missing)));
        }
        // Real CMU files end like this (07_12-walk.amc lacks its last ltoes line); the missing
        // bones keep zero channels, as in any frame that omits a bone.
        motion.warnings.emplace_back(
            core::ErrorKind::kInput, tok.Loc(end),
            fmt::format("file ends inside frame {}: bone {} and possibly others are missing; "
                        "they keep zero channels in that frame (truncated file?)",
                        frame_number, Quoted(missing)));
    }
    return motion;
}

Expected<anim::RawMotion> ReadAmcFile(const std::string& path, const anim::RawSkeleton& skeleton) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path));
    return ParseAmc(text, path, skeleton);
}

}  // namespace mocap::acclaim
