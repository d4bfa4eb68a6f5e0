// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "bvh/bvh_parser.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_set>

#include "acclaim/amc_parser.h"
#include "acclaim/tokenizer.h"
#include "anim/body_parts.h"  // the motion size limits, shared with AMC
#include "core/file_io.h"

namespace mocap::bvh {
namespace {

using acclaim::Describe;
using acclaim::KeywordIs;
using acclaim::Quoted;
using acclaim::Token;
using anim::Channel;
using anim::RawBone;
using core::Error;
using core::Expected;

// One BVH channel: a position or rotation about axis 0..2 (X, Y, Z) of the file.
struct BvhChannel {
    bool rotation = false;
    int axis = 0;
};

// A ROOT, JOINT or End Site as declared (file units, file axes).
struct Joint {
    std::string name;  // "End" for an End Site
    bool end_site = false;
    math::Vec3 offset{0, 0, 0};
    std::vector<BvhChannel> channels;
    std::size_t first_column = 0;  // where its channels begin in a frame line
    std::vector<int> children;     // indices into the joint list, in file order
    core::FileLoc loc;             // the ROOT / JOINT / End keyword
};

// Bone-frames (frames x bones, root included) allowed per byte of the file, and at least: a
// real BVH holds a few bytes per channel and three channels per joint, far under this.
constexpr long long kBoneFramesPerByte = 4;
constexpr long long kMinBoneFrameBudget = 1 << 20;

// The deepest nesting accepted: no skeleton has more joints than bones.
constexpr int kMaxDepth = anim::kMaxBones;

// How a file axis maps to ours: Z-up files are turned so that file Z is our Y and file Y our -Z.
struct AxisMap {
    std::array<int, 3> to{0, 1, 2};
    std::array<double, 3> sign{1, 1, 1};
    static AxisMap Identity() { return {}; }
    static AxisMap ZUpToYUp() { return {{0, 2, 1}, {1, -1, 1}}; }
    math::Vec3 Apply(const math::Vec3& v) const {
        math::Vec3 out;
        for (int a = 0; a < 3; ++a) out[to[a]] = sign[a] * v[a];
        return out;
    }
};

Channel ToChannel(const BvhChannel& c, const AxisMap& map) {
    static constexpr Channel kRotations[] = {Channel::kRx, Channel::kRy, Channel::kRz};
    static constexpr Channel kTranslations[] = {Channel::kTx, Channel::kTy, Channel::kTz};
    const int axis = map.to[c.axis];
    return c.rotation ? kRotations[axis] : kTranslations[axis];
}

// The order in which the listed rotations apply: the last listed first (BVH composes them
// left to right as written); axes not listed (angle 0) go last.
math::RotationOrder OrderOf(const std::vector<BvhChannel>& channels, const AxisMap& map) {
    std::string axes;
    for (auto it = channels.rbegin(); it != channels.rend(); ++it) {
        if (it->rotation) axes.push_back("XYZ"[map.to[it->axis]]);
    }
    for (char a : std::string("XYZ")) {
        if (axes.find(a) == std::string::npos) axes.push_back(a);
    }
    return *math::ParseRotationOrder(axes);
}

// The text after a UTF-8 byte order mark, which some Windows tools write.
std::string_view WithoutBom(std::string_view text) {
    return text.substr(0, 3) == "\xEF\xBB\xBF" ? text.substr(3) : text;
}

class BvhParser {
  public:
    BvhParser(std::string_view text, const std::string& filename, UpAxis up)
        : text_size_(text.size()), tok_(WithoutBom(text), filename), up_(up) {}

    Expected<BvhClip> Parse() {
        MOCAP_TRY(ExpectKeyword("hierarchy", "HIERARCHY at the start of a BVH file"));
        const Token root = NextInHierarchy();
        if (!root.is_word() || !KeywordIs(root.text, "root")) {
            return Unexpected(root, "ROOT and the root joint's name");
        }
        MOCAP_TRY(ParseJoint(root, /*end_site=*/false, /*depth=*/0));
        MOCAP_TRY(ExpectKeyword("motion", "MOTION after the hierarchy's last '}'"));
        BvhClip clip;
        ChooseAxesAndUnits(&clip);
        MOCAP_TRY(BuildSkeleton(&clip));
        MOCAP_TRY(ParseMotion(&clip));
        return clip;
    }

  private:
    Error ErrorAt(const Token& t, std::string message) const {
        return Error(core::ErrorKind::kInput, tok_.Loc(t), std::move(message));
    }
    Error Unexpected(const Token& t, std::string_view expected) const {
        return ErrorAt(t, fmt::format("unexpected {} (expected {})", Describe(t), expected));
    }

    // The hierarchy is free-form: line ends there are whitespace.
    Token NextInHierarchy() {
        while (tok_.Peek().kind == Token::Kind::kNewline) tok_.Next();
        return tok_.Next();
    }
    Expected<void> ExpectKeyword(std::string_view keyword, std::string_view expected) {
        const Token t = NextInHierarchy();
        if (!t.is_word() || !KeywordIs(t.text, keyword)) return Unexpected(t, expected);
        return {};
    }
    Expected<double> ExpectNumber(const Token& t, std::string_view what) const {
        return acclaim::NumberAt(tok_, t, what);
    }

    // After ROOT/JOINT/End (`keyword`): the name (or `Site`), `{`, OFFSET, CHANNELS (not for an
    // End Site), the children, `}`. Appends the joint and its subtree to joints_ in file order.
    Expected<int> ParseJoint(const Token& keyword, bool end_site, int depth) {
        if (depth > kMaxDepth) {
            return ErrorAt(keyword, fmt::format("joints nested deeper than {} (expected at most "
                                                "{} levels)",
                                                kMaxDepth, kMaxDepth));
        }
        const int index = static_cast<int>(joints_.size());
        Joint joint;
        joint.end_site = end_site;
        joint.loc = tok_.Loc(keyword);
        const Token name = NextInHierarchy();
        if (end_site) {
            // `End Site`; some exporters number it (`End Site5`).
            if (!name.is_word() || name.text.size() < 4 ||
                !KeywordIs(name.text.substr(0, 4), "site")) {
                return Unexpected(name, "Site after End");
            }
            joint.name = "End";
        } else {
            if (!name.is_word() || name.text == "{" || name.text == "}") {
                return Unexpected(name, "the joint's name");
            }
            joint.name = std::string(name.text);
            // 3ds Max writes names with spaces (`Bip01 R Hand`): the words up to the line's end
            // or its `{` are one name, single-spaced.
            while (tok_.Peek().is_word() && tok_.Peek().text != "{") {
                joint.name += " ";
                joint.name += tok_.Next().text;
            }
            if (!names_.insert(joint.name).second) {
                return ErrorAt(name, fmt::format("joint {} is declared twice (expected unique "
                                                 "joint names)",
                                                 Quoted(name.text)));
            }
            if (++num_joints_ > anim::kMaxBones) {
                return ErrorAt(name, fmt::format("more than {} joints (expected at most {})",
                                                 anim::kMaxBones, anim::kMaxBones));
            }
        }
        const Token open = NextInHierarchy();
        if (!open.is_word() || open.text != "{") return Unexpected(open, "'{'");
        const Token offset = NextInHierarchy();
        if (!offset.is_word() || !KeywordIs(offset.text, "offset")) {
            return Unexpected(offset, "OFFSET and three numbers");
        }
        for (int a = 0; a < 3; ++a) {
            MOCAP_ASSIGN_OR_RETURN(joint.offset[a], ExpectNumber(NextInHierarchy(), "OFFSET"));
        }
        joints_.push_back(std::move(joint));
        Token t = NextInHierarchy();
        if (!end_site && t.is_word() && KeywordIs(t.text, "channels")) {
            MOCAP_TRY(ParseChannels(index));
            t = NextInHierarchy();
        }
        while (!(t.is_word() && t.text == "}")) {
            const bool child_joint = !end_site && t.is_word() && KeywordIs(t.text, "joint");
            const bool child_end = !end_site && t.is_word() && KeywordIs(t.text, "end");
            if (!child_joint && !child_end) {
                return Unexpected(t, end_site ? "'}' closing the End Site"
                                              : "JOINT, End Site or '}' closing the joint");
            }
            MOCAP_ASSIGN_OR_RETURN(const int child, ParseJoint(t, child_end, depth + 1));
            joints_[index].children.push_back(child);
            t = NextInHierarchy();
        }
        return index;
    }

    Expected<void> ParseChannels(int index) {
        long long count = 0;
        const Token n = NextInHierarchy();
        if (!n.is_word() || !acclaim::ParseInteger(n.text, &count) || count < 0 || count > 6) {
            return Unexpected(n, "the channel count, 0 to 6");
        }
        Joint& joint = joints_[index];
        joint.first_column = static_cast<std::size_t>(total_channels_);
        for (long long i = 0; i < count; ++i) {
            const Token c = NextInHierarchy();
            MOCAP_ASSIGN_OR_RETURN(const BvhChannel channel, ChannelOf(c));
            for (const BvhChannel& seen : joint.channels) {
                if (seen.rotation == channel.rotation && seen.axis == channel.axis) {
                    return ErrorAt(c, fmt::format("channel {} is listed twice for joint {} "
                                                  "(expected each channel once)",
                                                  Quoted(c.text), Quoted(joint.name)));
                }
            }
            joint.channels.push_back(channel);
        }
        total_channels_ += static_cast<int>(count);
        return {};
    }

    Expected<BvhChannel> ChannelOf(const Token& c) const {
        static constexpr std::string_view kNames[] = {"xposition", "yposition", "zposition",
                                                      "xrotation", "yrotation", "zrotation"};
        for (int i = 0; i < 6; ++i) {
            if (c.is_word() && KeywordIs(c.text, kNames[i])) return BvhChannel{i >= 3, i % 3};
        }
        return Unexpected(c,
                          "a channel: Xposition, Yposition, Zposition, Xrotation, Yrotation "
                          "or Zrotation");
    }

    // Rest-pose position of every joint and End Site (file units, file axes, the root at 0).
    std::vector<math::Vec3> RestPositions() const {
        std::vector<math::Vec3> at(joints_.size(), math::Vec3::Zero());
        for (std::size_t j = 0; j < joints_.size(); ++j) {
            for (int c : joints_[j].children) at[c] = at[j] + joints_[c].offset;
        }
        return at;
    }

    // True when the file is Z up. From the head and the feet when their names say which they are
    // (the axis from the feet to the head); else from the rest pose's extent (Z up when it is
    // much taller along Z than along Y: a T-pose's arms may span as much as its height).
    bool GuessZUp(const std::vector<math::Vec3>& at, const math::Vec3& extent) const {
        int head = -1;
        math::Vec3 feet = math::Vec3::Zero();
        int num_feet = 0;
        for (std::size_t j = 0; j < joints_.size(); ++j) {
            if (joints_[j].end_site) continue;
            const std::string& name = joints_[j].name;
            if (head < 0 && anim::IsBodyPartName(name, anim::BodyPart::kHead)) {
                head = static_cast<int>(j);
            }
            if (anim::IsBodyPartName(name, anim::BodyPart::kLeftFoot) ||
                anim::IsBodyPartName(name, anim::BodyPart::kRightFoot)) {
                feet += at[j];
                ++num_feet;
            }
        }
        if (head >= 0 && num_feet > 0) {
            const math::Vec3 up = at[head] - feet / num_feet;
            if (up.z() > std::abs(up.y()) && up.z() > std::abs(up.x())) return true;
            if (up.y() > std::abs(up.z()) && up.y() > std::abs(up.x())) return false;
        }
        return extent.z() > 1.5 * extent.y();
    }

    void ChooseAxesAndUnits(BvhClip* clip) {
        const std::vector<math::Vec3> at = RestPositions();
        math::Vec3 lo = math::Vec3::Zero(), hi = math::Vec3::Zero();
        for (const math::Vec3& p : at) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        const math::Vec3 extent = hi - lo;
        clip->up_guessed = up_ == UpAxis::kAuto;
        clip->z_up = up_ == UpAxis::kZ || (up_ == UpAxis::kAuto && GuessZUp(at, extent));
        map_ = clip->z_up ? AxisMap::ZUpToYUp() : AxisMap::Identity();
        clip->rest_height = clip->z_up ? extent.z() : extent.y();
        struct Unit {
            const char* name;
            double metres;
        };
        static constexpr Unit kUnits[] = {{"m", 1.0},
                                          {"cm", 0.01},
                                          {"mm", 0.001},
                                          {"inch", 0.0254},
                                          {"CMU unit (1/0.45 inch)", 0.0254 / 0.45}};
        Unit best = kUnits[0];
        if (clip->rest_height > 0 && std::isfinite(clip->rest_height)) {
            double best_miss = std::numeric_limits<double>::infinity();
            for (const Unit& u : kUnits) {
                const double miss = std::abs(std::log(clip->rest_height * u.metres / 1.7));
                if (miss < best_miss) best_miss = miss, best = u;
            }
        }
        clip->unit_name = best.name;
        clip->skeleton.length_unit = 0.0254 / best.metres;
        clip->num_joints = num_joints_;
        clip->num_end_sites = static_cast<int>(joints_.size()) - num_joints_;
    }

    // Bones in file (depth-first) order, so that a frame line is a RawMotion row.
    Expected<void> BuildSkeleton(BvhClip* clip) {
        anim::RawSkeleton& s = clip->skeleton;
        s.angles_in_degrees = true;
        s.root_loc = joints_[0].loc;
        s.name = joints_[0].name;  // the root joint's (the root itself is no bone)
        const Joint& root = joints_[0];
        s.root_position = map_.Apply(root.offset);
        for (const BvhChannel& c : root.channels) {
            s.root_order.push_back(ToChannel(c, map_));
            if (!c.rotation) s.root_position[map_.to[c.axis]] = 0;  // the channel replaces it
        }
        s.root_axis_order = OrderOf(root.channels, map_);
        row_index_.assign(static_cast<std::size_t>(total_channels_), 0);
        for (std::size_t k = 0; k < root.channels.size(); ++k) row_index_[k] = static_cast<int>(k);
        next_row_index_ = static_cast<int>(root.channels.size());
        AttachChildren(0, RawBone::kRootParent, &s);
        if (s.bones.empty()) {  // (Validate's own message speaks of an ASF's :bonedata)
            return Error(core::ErrorKind::kInput, s.root_loc,
                         fmt::format("ROOT {} has no JOINT and no End Site away from it (expected "
                                     "a skeleton of at least one bone)",
                                     Quoted(root.name)));
        }
        return s.Validate();
    }

    // A connector's name: `J>CHILD`, or, where a joint or an earlier connector has that name
    // (two End Sites of one joint would both give `J>End`), the first free of `J>CHILD2`,
    // `J>CHILD3`, ... (joints keep their own names: the user names them).
    std::string ConnectorName(const std::string& base) {
        std::string name = base;
        for (int k = 2; names_.count(name) != 0 || connector_names_.count(name) != 0; ++k) {
            name = base + std::to_string(k);
        }
        connector_names_.insert(name);
        return name;
    }

    static bool HasPosition(const Joint& joint) {
        for (const BvhChannel& c : joint.channels) {
            if (!c.rotation) return true;
        }
        return false;
    }
    // True when joint `j`'s own bone reaches its one child: a non-root joint with one child
    // that does not move on its own (a moving child hangs from a connector that stretches).
    bool ReachesOnlyChild(int j) const {
        const Joint& joint = joints_[j];
        return j != 0 && joint.children.size() == 1 && !HasPosition(joints_[joint.children[0]]);
    }

    // Adds the bones of joint `j`'s children (and their subtrees), hanging from bone `parent`.
    // A child with position channels hangs from a connector that carries them, so that it moves
    // with its subtree and the connector stretches from the parent joint to it.
    void AttachChildren(int j, int parent, anim::RawSkeleton* s) {
        const Joint& joint = joints_[j];
        for (int c : joint.children) {
            const Joint& child = joints_[c];
            int hang_from = parent;
            if (!ReachesOnlyChild(j) && (HasPosition(child) || !child.offset.isZero(0.0))) {
                hang_from =
                    AddBone(ConnectorName(joint.name + ">" + child.name), child.loc, parent, c,
                            /*positions=*/true, child.offset, s);
            }
            if (child.end_site) continue;
            const math::Vec3 reach =
                ReachesOnlyChild(c) ? joints_[child.children[0]].offset : math::Vec3::Zero();
            const int bone =
                AddBone(child.name, child.loc, hang_from, c, /*positions=*/false, reach, s);
            AttachChildren(c, bone, s);
        }
    }

    // Adds a bone carrying joint `j`'s position channels (`positions`) or its rotations, and
    // records where each lands in a RawMotion row (bones are added in row order).
    int AddBone(std::string name, const core::FileLoc& loc, int parent, int j, bool positions,
                const math::Vec3& reach, anim::RawSkeleton* s) {
        RawBone b;
        b.id = static_cast<int>(s->bones.size()) + 1;
        b.name = std::move(name);
        const math::Vec3 v = map_.Apply(reach);
        b.length = v.norm();
        b.direction = b.length > 0 ? math::Vec3(v / b.length) : math::Vec3::Zero();
        if (b.length > 0 && !std::isfinite(b.length)) {  // huge offsets: keep the direction
            b.direction = v / v.cwiseAbs().maxCoeff();
        }
        const Joint& joint = joints_[j];
        for (std::size_t k = 0; k < joint.channels.size(); ++k) {
            if (joint.channels[k].rotation == positions) continue;
            b.dofs.push_back(ToChannel(joint.channels[k], map_));
            row_index_[joint.first_column + k] = next_row_index_++;
        }
        b.axis_order = OrderOf(joint.channels, map_);
        b.parent = parent;
        b.decl_loc = loc;
        b.parent_loc = loc;
        s->bones.push_back(std::move(b));
        return static_cast<int>(s->bones.size()) - 1;
    }

    // Per value of a frame line: its sign (axis turning), the OFFSET it replaces, its name.
    struct Column {
        double sign = 1;
        double rest = 0;  // subtracted: a non-root position channel replaces the OFFSET
        bool length = false;
        int row_index = 0;  // where it goes in the RawMotion row
        std::string what;
    };
    std::vector<Column> Columns() const {
        std::vector<Column> columns;
        for (std::size_t j = 0; j < joints_.size(); ++j) {
            for (const BvhChannel& c : joints_[j].channels) {
                Column col;
                col.sign = map_.sign[c.axis];
                col.length = !c.rotation;
                if (!c.rotation && j != 0) col.rest = joints_[j].offset[c.axis];
                col.row_index = row_index_[columns.size()];
                col.what = fmt::format("{} {}{}", joints_[j].name, "XYZ"[c.axis],
                                       c.rotation ? "rotation" : "position");
                columns.push_back(std::move(col));
            }
        }
        return columns;
    }

    Expected<void> ParseMotion(BvhClip* clip) {
        const Token frames_word = NextInHierarchy();
        const bool glued = frames_word.is_word() && frames_word.text.size() > 7 &&
                           KeywordIs(frames_word.text.substr(0, 7), "frames:");
        if (!frames_word.is_word() || (!glued && !KeywordIs(frames_word.text, "frames:"))) {
            return Unexpected(frames_word, "'Frames:' and the frame count");
        }
        Token count_token = glued ? frames_word : tok_.Next();
        if (glued) {  // `Frames:375`
            count_token.text.remove_prefix(7);
            count_token.column += 7;
        }
        long long frames = 0;
        if (!count_token.is_word() || !acclaim::ParseInteger(count_token.text, &frames) ||
            frames < 1 || frames > acclaim::kMaxAmcFrames) {
            return Unexpected(count_token,
                              fmt::format("the frame count, 1 to {}", acclaim::kMaxAmcFrames));
        }
        // The token that is wrong is pointed at: `Frame` when it is not there (a frame line
        // right after `Frames: N`), else `Time:`.
        const Token frame_word = NextInHierarchy();
        if (!frame_word.is_word() || !KeywordIs(frame_word.text, "frame")) {
            return Unexpected(frame_word, "'Frame Time:' and the seconds per frame");
        }
        const Token time_word = tok_.Next();
        if (!time_word.is_word() || !KeywordIs(time_word.text, "time:")) {
            return Unexpected(time_word, "'Frame Time:' and the seconds per frame");
        }
        const Token time_token = tok_.Next();
        MOCAP_ASSIGN_OR_RETURN(clip->frame_time_s, ExpectNumber(time_token, "Frame Time"));
        if (!(clip->frame_time_s >= 1e-5 && clip->frame_time_s <= 1e3)) {
            return ErrorAt(time_token, fmt::format("Frame Time is {} s (expected 1e-05 to 1000 "
                                                   "seconds per frame)",
                                                   Quoted(time_token.text)));
        }
        const long long bones = static_cast<long long>(clip->skeleton.bones.size()) + 1;
        if (frames * total_channels_ > acclaim::kMaxAmcValues ||
            frames * bones > acclaim::kMaxAmcBoneFrames) {
            return ErrorAt(count_token,
                           fmt::format("{} frames of {} channels and {} bones is over the limits "
                                       "({} values, {} bone-frames)",
                                       frames, total_channels_, bones, acclaim::kMaxAmcValues,
                                       acclaim::kMaxAmcBoneFrames));
        }
        // Joints with no channels cost no text but a rotation per frame each in the clip: the
        // bone-frames are bounded by the file's size too, so memory follows what the file holds.
        const long long max_bone_frames = std::max<long long>(
            kMinBoneFrameBudget, kBoneFramesPerByte * static_cast<long long>(text_size_));
        if (frames * bones > max_bone_frames) {
            return ErrorAt(count_token,
                           fmt::format("{} frames of {} bones is {} bone-frames, more than this "
                                       "{}-byte file can describe (expected at most {} per byte, "
                                       "{} in all)",
                                       frames, bones, frames * bones, text_size_,
                                       kBoneFramesPerByte, max_bone_frames));
        }
        anim::RawMotion& m = clip->motion;
        m.angles_in_degrees = true;
        m.first_frame_number = 1;
        m.num_frames = static_cast<int>(frames);
        m.layout = anim::ChannelLayout::Of(clip->skeleton);
        m.values.reserve(std::min<std::size_t>(frames * total_channels_, text_size_ / 2 + 1));
        return ParseFrames(frames, m);
    }

    Expected<void> ParseFrames(long long frames, anim::RawMotion& m) {
        const std::vector<Column> columns = Columns();
        MOCAP_TRY(EndOfLine("after the header"));
        std::vector<double> row(columns.size());
        for (long long f = 0; f < frames; ++f) {
            if (columns.empty()) break;
            while (tok_.Peek().kind == Token::Kind::kNewline) tok_.Next();
            for (std::size_t i = 0; i < columns.size(); ++i) {
                const Token t = tok_.Next();
                if (t.kind == Token::Kind::kEnd && i == 0) {
                    return ErrorAt(t, fmt::format("the file ends after {} of the {} frames that "
                                                  "Frames: says (a file cut short?)",
                                                  f, frames));
                }
                if (!t.is_word()) {
                    return ErrorAt(t, fmt::format("frame {} has {} values, found {} (expected {} "
                                                  "values: one per channel)",
                                                  f + 1, i, Describe(t), columns.size()));
                }
                MOCAP_ASSIGN_OR_RETURN(double v, ExpectNumber(t, columns[i].what));
                v = columns[i].sign * (v - columns[i].rest);
                if (columns[i].length && std::abs(v) > m.largest_length.size) {
                    m.largest_length = {std::abs(v), tok_.Loc(t), columns[i].what};
                }
                row[columns[i].row_index] = v;
            }
            m.values.insert(m.values.end(), row.begin(), row.end());
            const Token end = tok_.Next();
            if (end.kind == Token::Kind::kEnd) {
                return ErrorAt(end,
                               "the last line has no line break (a file cut short? expected "
                               "a line end after the last value)");
            }
            if (!end.ends_line()) {
                return ErrorAt(end, fmt::format("frame {} has more than {} values (expected one "
                                                "per channel)",
                                                f + 1, columns.size()));
            }
        }
        const Token rest = NextInHierarchy();
        if (rest.kind != Token::Kind::kEnd) {
            return Unexpected(rest, fmt::format("the end of the file after the {} frames that "
                                                "Frames: says",
                                                frames));
        }
        if (columns.empty()) m.values.clear();
        return {};
    }

    Expected<void> EndOfLine(std::string_view after) {
        const Token t = tok_.Next();
        if (t.ends_line()) return {};
        return ErrorAt(t,
                       fmt::format("unexpected {} {} (expected end of line)", Describe(t), after));
    }

    std::size_t text_size_;
    acclaim::Tokenizer tok_;
    UpAxis up_;
    AxisMap map_;
    std::vector<Joint> joints_;
    std::unordered_set<std::string> names_;            // the joints' (ROOT and JOINT)
    std::unordered_set<std::string> connector_names_;  // the connector bones' given so far
    int num_joints_ = 0;
    int total_channels_ = 0;
    std::vector<int> row_index_;  // per frame-line column: its index in a RawMotion row
    int next_row_index_ = 0;
};

}  // namespace

Expected<BvhClip> ParseBvh(std::string_view text, const std::string& filename, UpAxis up) {
    return BvhParser(text, filename, up).Parse();
}

Expected<BvhClip> ReadBvhFile(const std::string& path, UpAxis up) {
    MOCAP_ASSIGN_OR_RETURN(const std::string text, core::ReadTextFile(path));
    return ParseBvh(text, path, up);
}

bool IsBvhPath(std::string_view path) { return core::HasExtension(path, ".bvh"); }

}  // namespace mocap::bvh
