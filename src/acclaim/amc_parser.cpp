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

// The header lines, kept verbatim: everything before the first line that is not a comment, a
// keyword or blank. Each line loses its leading and trailing blanks (and a CR); blank lines are
// dropped. Appends to `header`.
void ReadHeaderLines(std::string_view text, std::vector<std::string>* header) {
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
            header->emplace_back(line.substr(first));
        }
        pos = eol + 1;
    }
}

// One pass over an AMC text, filling a RawMotion laid out for `skeleton`.
//
// Bones are named by their file index: 0 is the root, i + 1 is skeleton.bones[i]. The parser
// borrows `text`, `filename` and `skeleton`, which must outlive it: tokens view `text` and
// index_of_ views the skeleton's names, while the motion copies all it keeps. Run() is called
// once; it moves the motion out.
//
// Invariants between lines, with F = motion_.num_frames:
//  - motion_.values holds F rows of row_ channel values (zero where no bone line set them);
//  - seen_in_frame_[b] is the last frame index (0-based) that listed bone b, or -1;
//  - bones_in_frame_ counts the bone lines of frame F - 1 so far, bones_in_previous_frame_ those
//    of frame F - 2 (-1 while F < 2);
//  - expected_number_ is the number the next frame line must carry (the last one + 1).
class AmcParser {
  public:
    AmcParser(std::string_view text, const std::string& filename, const anim::RawSkeleton& skeleton)
        : text_(text), filename_(filename), skeleton_(skeleton), tok_(text, filename) {
        // Where the last line starts, when the text does not end with a line break (see
        // CutShortError); npos otherwise.
        if (!text.empty() && text.back() != '\n') {
            const std::size_t last_break = text.rfind('\n');
            last_line_start_ = last_break == std::string_view::npos ? 0 : last_break + 1;
        }
        motion_.angles_in_degrees = skeleton.angles_in_degrees;
        motion_.layout = anim::ChannelLayout::Of(skeleton);
        row_ = motion_.layout.channels_per_frame;
        num_bones_ = static_cast<int>(skeleton.bones.size()) + 1;
        seen_in_frame_.assign(num_bones_, -1);
    }

    Expected<anim::RawMotion> Run() {
        ReadHeaderLines(text_, &motion_.header);
        IndexBoneNames();
        MOCAP_TRY(ParseBody());
        const Token end = tok_.Next();
        MOCAP_TRY(CheckEnd(end));
        if (largest_.size > 0) {
            motion_.largest_length = {
                largest_.size, tok_.Loc(largest_.token),
                fmt::format("{} {}", NameOf(largest_.bone), anim::ToString(largest_.channel))};
        }
        return std::move(motion_);
    }

  private:
    Error ErrorAt(const Token& t, std::string message) const {
        return Error(core::ErrorKind::kInput, tok_.Loc(t), std::move(message));
    }

    // The dof order and the name of the bone at `file_index` (0 = root).
    const std::vector<anim::Channel>& DofsOf(int file_index) const {
        return file_index == 0 ? skeleton_.root_order : skeleton_.bones[file_index - 1].dofs;
    }
    const std::string& NameOf(int file_index) const {
        static const std::string kRoot = "root";
        return file_index == 0 ? kRoot : skeleton_.bones[file_index - 1].name;
    }

    // Fills index_of_: bone name (viewing the skeleton's strings) -> file index. On a repeated
    // name the first bone keeps it.
    void IndexBoneNames() {
        index_of_.reserve(num_bones_ * 2);
        index_of_.emplace("root", 0);
        for (int i = 1; i < num_bones_; ++i) index_of_.emplace(skeleton_.bones[i - 1].name, i);
    }

    // Reads lines up to the end of the text: header keywords, frame number lines and bone lines.
    // Stops at the first error; leaves the tokenizer at the end of the text.
    Expected<void> ParseBody() {
        for (;;) {
            const Token first = tok_.Next();
            if (OnUnterminatedLastLine(first)) return CutShortError(first);
            if (first.kind == Token::Kind::kNewline) continue;
            if (first.kind == Token::Kind::kEnd) return {};
            if (first.kind != Token::Kind::kWord) {
                return ErrorAt(first, fmt::format("unexpected {} (expected a frame number or a "
                                                  "bone line)",
                                                  Describe(first)));
            }
            if (first.text.front() == ':') {
                MOCAP_TRY(ParseKeyword(first));
                continue;
            }
            if (IsOutOfRangeNumber(first.text, /*integer=*/true)) {
                return ErrorAt(first, fmt::format("frame number {} is out of range (expected 0 to "
                                                  "1000000000)",
                                                  Quoted(first.text)));
            }
            long long number = 0;
            if (ParseInteger(first.text, &number)) {
                MOCAP_TRY(ParseFrameNumberLine(first, number));
                continue;
            }
            MOCAP_TRY(ParseBoneLine(first));
        }
    }

    // True when `first`, the first token of a line, is on a last line that has no line break:
    // the end-of-file token when the text ends with blanks or a comment after its last line
    // break, or a token of the last line itself.
    bool OnUnterminatedLastLine(const Token& first) const {
        if (last_line_start_ == std::string_view::npos) return false;
        if (first.kind == Token::Kind::kEnd) return true;
        return first.kind != Token::Kind::kNewline &&
               static_cast<std::size_t>(first.text.data() - text_.data()) >= last_line_start_;
    }

    // The error for a text whose last line has no line break, located at the end of the text
    // (`first` is a token of that line). AMC writers end every line (ours does: amc_writer.cpp),
    // so the file was cut short, and a cut inside a line cannot be told from a whole line: "0.55"
    // cut to "0.5" still reads as a number, a different one. This holds even when only the final
    // line break is missing: that file is byte for byte one cut just after its last value, which
    // may have lost digits. Refusing it costs the writer of such a file one line break; accepting
    // it would read any cut inside the last number as a wrong value, without a word.
    Error CutShortError(const Token& first) const {
        const int column = static_cast<int>(text_.size() - last_line_start_) + 1;
        return Error(core::ErrorKind::kInput, core::FileLoc{filename_, first.line, column},
                     "the file ends inside a line (cut short? expected a line break at the end "
                     "of every line)");
    }

    // A `:KEYWORD` line (`keyword` is its first token). Only allowed before the first frame;
    // :DEGREES and :RADIANS set the angle unit, the rest of the line is skipped.
    Expected<void> ParseKeyword(const Token& keyword) {
        if (motion_.num_frames > 0) {
            return ErrorAt(keyword, fmt::format("header keyword {} after the first frame "
                                                "(expected bone data)",
                                                Quoted(keyword.text)));
        }
        if (KeywordIs(keyword.text, ":degrees")) motion_.angles_in_degrees = true;
        if (KeywordIs(keyword.text, ":radians")) motion_.angles_in_degrees = false;
        tok_.SkipLine();
        return {};
    }

    // A frame number line: `first` is the number token, `number` its value. Checks the line,
    // the numbering and the previous frame, then starts a new frame of zero channels.
    Expected<void> ParseFrameNumberLine(const Token& first, long long number) {
        const Token rest = tok_.Next();
        if (!rest.ends_line()) {
            return ErrorAt(rest, fmt::format("unexpected {} after frame number {} (expected end "
                                             "of line)",
                                             Describe(rest), number));
        }
        if (motion_.num_frames == 0) {
            if (number < 0 || number > 1'000'000'000) {
                return ErrorAt(first, fmt::format("frame number {} is out of range (expected 0 "
                                                  "to 1000000000)",
                                                  number));
            }
            motion_.first_frame_number = static_cast<int>(number);
        } else if (number != expected_number_) {
            return ErrorAt(first, fmt::format("frame number {} out of sequence (expected {})",
                                              number, expected_number_));
        }
        if (motion_.num_frames > 0 && bones_in_frame_ == 0) {
            return ErrorAt(first, fmt::format("frame {} has no bone lines (expected bone lines "
                                              "after each frame number)",
                                              expected_number_ - 1));
        }
        MOCAP_TRY(CheckRoomForFrame(first, number));
        expected_number_ = number + 1;
        if (motion_.num_frames > 0) bones_in_previous_frame_ = bones_in_frame_;
        bones_in_frame_ = 0;
        ++motion_.num_frames;
        motion_.values.resize(motion_.values.size() + row_, 0.0);
        return {};
    }

    // Fails (at `first`, the frame number token) when one more frame would pass kMaxAmcFrames,
    // kMaxAmcValues channel values or kMaxAmcBoneFrames bone-frames.
    Expected<void> CheckRoomForFrame(const Token& first, long long number) const {
        if (motion_.num_frames >= kMaxAmcFrames) {
            return ErrorAt(first, fmt::format("more than {} frames (the limit: 10 hours at 120 "
                                              "fps)",
                                              kMaxAmcFrames));
        }
        const long long frames = motion_.num_frames + 1;
        if (frames * row_ > kMaxAmcValues || frames * num_bones_ > kMaxAmcBoneFrames) {
            return ErrorAt(
                first,
                fmt::format("frame {}: the motion is too large: {} frames of {} bones "
                            "and {} channels (the limits are {} channel values and "
                            "{} bone-frames)",
                            number, frames, num_bones_, row_, kMaxAmcValues, kMaxAmcBoneFrames));
        }
        return {};
    }

    // A bone line `name v1 v2 ...` of the current frame (`first` is the name token). Records the
    // bone as seen, and its order in frame 0, then reads its values into the frame's row.
    Expected<void> ParseBoneLine(const Token& first) {
        const auto it = index_of_.find(first.text);
        if (it == index_of_.end()) {
            return ErrorAt(first, fmt::format("unknown bone {} (expected a bone of the skeleton "
                                              "or a frame number)",
                                              Quoted(first.text)));
        }
        if (motion_.num_frames == 0) {
            return ErrorAt(first, fmt::format("bone data for {} before the first frame number "
                                              "(expected a frame number line)",
                                              Quoted(first.text)));
        }
        const int bone = it->second;
        const int frame = motion_.num_frames - 1;
        if (seen_in_frame_[bone] == frame) {
            return ErrorAt(first, fmt::format("bone {} appears twice in frame {}",
                                              Quoted(first.text), expected_number_ - 1));
        }
        seen_in_frame_[bone] = frame;
        ++bones_in_frame_;
        if (frame == 0) motion_.bone_order.push_back(bone);
        double* out = motion_.values.data() + static_cast<std::size_t>(frame) * row_ +
                      motion_.layout.offsets[bone];
        return ReadBoneValues(bone, out);
    }

    // Reads exactly DofsOf(bone).size() finite numbers (file units: degrees or radians, file
    // lengths) into out[0..], then expects the end of the line. `out` points into motion_.values.
    Expected<void> ReadBoneValues(int bone, double* out) {
        const auto& dofs = DofsOf(bone);
        for (std::size_t c = 0; c < dofs.size(); ++c) {
            const Token v = tok_.Next();
            if (v.ends_line()) {
                return ErrorAt(
                    v, fmt::format("bone {} has {} values, expected {} ({})", Quoted(NameOf(bone)),
                                   c, dofs.size(), DofNames(dofs)));
            }
            MOCAP_ASSIGN_OR_RETURN(out[c], ParseValue(v, bone, dofs[c]));
        }
        const Token extra = tok_.Next();
        if (!extra.ends_line()) {
            return ErrorAt(extra, fmt::format("bone {} has more than {} values ({}); unexpected "
                                              "{} (expected end of line)",
                                              Quoted(NameOf(bone)), dofs.size(), DofNames(dofs),
                                              Describe(extra)));
        }
        return {};
    }

    // The value of token `v` (not a line end) for channel `channel` of `bone`: a finite number.
    Expected<double> ParseValue(const Token& v, int bone, anim::Channel channel) {
        double value = 0;
        if (v.is_word() && IsOutOfRangeNumber(v.text)) {
            return ErrorAt(v, fmt::format("{} {} is {}, out of range (expected a finite number)",
                                          NameOf(bone), anim::ToString(channel), Quoted(v.text)));
        }
        if (!v.is_word() || !ParseNumber(v.text, &value)) {
            return ErrorAt(v, fmt::format("expected a number for {} {}, found {}", NameOf(bone),
                                          anim::ToString(channel), Describe(v)));
        }
        if (!std::isfinite(value)) {
            return ErrorAt(v, fmt::format("{} {} is {} (expected a finite number)", NameOf(bone),
                                          anim::ToString(channel), Quoted(v.text)));
        }
        if (!anim::IsRotation(channel) && std::abs(value) > largest_.size) {
            largest_ = {std::abs(value), v, bone, channel};
        }
        return value;
    }

    // After the last line (`end` is the end-of-file token): fails with no frames or when the
    // last frame has no bone lines; warns when it lists fewer bones than the frame before it.
    Expected<void> CheckEnd(const Token& end) {
        if (motion_.num_frames == 0) {
            return Error(core::ErrorKind::kInput, core::FileLoc{filename_, 0, 0},
                         "no frames (expected a frame number line followed by bone lines)");
        }
        if (bones_in_frame_ != 0 && bones_in_frame_ >= bones_in_previous_frame_) return {};
        const std::string missing = FirstMissingBone();
        const long long frame_number = expected_number_ - 1;
        if (bones_in_frame_ == 0) {
            return ErrorAt(end, fmt::format("file ends after frame number {} with no bone lines "
                                            "(truncated file? expected bone lines such as {})",
                                            frame_number, Quoted(missing)));
        }
        // Real CMU files end like this (07_12-walk.amc lacks its last ltoes line); the missing
        // bones keep zero channels, as in any frame that omits a bone.
        motion_.warnings.emplace_back(
            core::ErrorKind::kInput, tok_.Loc(end),
            fmt::format("file ends inside frame {}: bone {} and possibly others are missing; "
                        "they keep zero channels in that frame (truncated file?)",
                        frame_number, Quoted(missing)));
        return {};
    }

    // The name of the first bone (in file order) that the frame before the last one listed, or,
    // when the last frame has no bone lines, the first bone with dofs; "" when there is none.
    std::string FirstMissingBone() const {
        std::string missing;
        const int last = motion_.num_frames - 1;
        for (int b = 0; b < num_bones_ && missing.empty(); ++b) {
            if (seen_in_frame_[b] == last - 1 || (bones_in_frame_ == 0 && !DofsOf(b).empty())) {
                missing = NameOf(b);
            }
        }
        return missing;
    }

    std::string_view text_;
    const std::string& filename_;
    const anim::RawSkeleton& skeleton_;
    Tokenizer tok_;
    anim::RawMotion motion_;
    int row_ = 0;                                         // channel values per frame
    int num_bones_ = 0;                                   // root included
    std::unordered_map<std::string_view, int> index_of_;  // views skeleton_'s names
    std::vector<int> seen_in_frame_;
    int bones_in_frame_ = 0;
    int bones_in_previous_frame_ = -1;
    long long expected_number_ = 0;
    std::size_t last_line_start_ = std::string_view::npos;  // see OnUnterminatedLastLine
    // The translation or length value largest in size so far (RawMotion::largest_length).
    struct Largest {
        double size = 0;
        Token token;
        int bone = 0;
        anim::Channel channel = anim::Channel::kTx;
    } largest_;
};

}  // namespace

Expected<anim::RawMotion> ParseAmc(std::string_view text, const std::string& filename,
                                   const anim::RawSkeleton& skeleton) {
    return AmcParser(text, filename, skeleton).Run();
}

Expected<anim::RawMotion> ReadAmcFile(const std::string& path, const anim::RawSkeleton& skeleton) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path));
    return ParseAmc(text, path, skeleton);
}

}  // namespace mocap::acclaim
