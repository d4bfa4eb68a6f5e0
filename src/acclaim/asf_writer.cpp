// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/asf_writer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <map>
#include <vector>

namespace mocap::acclaim {
namespace {

// Three numbers, -0 written as 0.
std::string Vec(const math::Vec3& v) {
    return fmt::format("{} {} {}", v.x() + 0.0, v.y() + 0.0, v.z() + 0.0);
}

std::string Channels(const std::vector<anim::Channel>& dofs, bool upper) {
    std::string text;
    for (anim::Channel c : dofs) {
        std::string name(anim::ToString(c));
        if (upper) {
            for (char& ch : name)
                ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
        }
        if (!text.empty()) text += ' ';
        text += name;
    }
    return text;
}

void WriteBone(const anim::RawBone& bone, int id, fmt::memory_buffer* out) {
    auto o = std::back_inserter(*out);
    const bool pointless = bone.direction.isZero();
    fmt::format_to(o, "  begin\n     id {}\n     name {}\n     direction {}\n     length {}\n", id,
                   bone.name, pointless ? "0 1 0" : Vec(bone.direction), bone.length);
    fmt::format_to(o, "     axis {} {}\n", Vec(bone.axis), math::ToString(bone.axis_order));
    if (!bone.dofs.empty()) fmt::format_to(o, "     dof {}\n", Channels(bone.dofs, false));
    for (std::size_t i = 0; i < bone.limits.size(); ++i) {
        fmt::format_to(o, "     {}({} {})\n", i == 0 ? "limits " : "       ", bone.limits[i].lo,
                       bone.limits[i].hi);
    }
    fmt::format_to(o, "  end\n");
}

}  // namespace

core::Expected<anim::RawSkeleton> WithAsfNames(anim::RawSkeleton skeleton) {
    auto asf_name = [](std::string name) {
        for (char& c : name) {
            if (c == ' ' || c == '\t' || c == '#') c = '_';
        }
        return name;
    };
    skeleton.name = asf_name(skeleton.name);
    std::map<std::string, std::string> written{{"root", "root"}};  // as written -> as read
    for (anim::RawBone& bone : skeleton.bones) {
        std::string name = asf_name(bone.name);
        const auto [it, fresh] = written.emplace(name, bone.name);
        if (!fresh) {
            return core::Error(
                core::ErrorKind::kInput, bone.decl_loc,
                fmt::format("bone '{}' would be written to ASF as '{}', the name of {} (expected "
                            "names that stay apart once a space, tab or # becomes _: ASF names "
                            "are single words)",
                            bone.name, name,
                            it->second == "root" ? std::string("the root")
                                                 : fmt::format("bone '{}'", it->second)));
        }
        bone.name = std::move(name);
    }
    return skeleton;
}

namespace {

// The channels of `dofs` that `kind` picks, put in the order `rank` gives them, in the places
// those channels held; `limits` (empty, or one per dof) follow their dofs.
template <typename Pick, typename Rank>
void SortChannels(Pick kind, Rank rank, std::vector<anim::Channel>* dofs,
                  std::vector<anim::DofLimit>* limits) {
    std::vector<std::size_t> places;  // where the picked channels are
    for (std::size_t i = 0; i < dofs->size(); ++i) {
        if (kind((*dofs)[i])) places.push_back(i);
    }
    std::vector<std::size_t> sorted = places;  // the same places, ranked
    auto turn = [&](std::size_t i) { return rank((*dofs)[i]); };
    std::stable_sort(sorted.begin(), sorted.end(),
                     [&](std::size_t a, std::size_t b) { return turn(a) < turn(b); });
    const std::vector<anim::Channel> old_dofs = *dofs;
    const std::vector<anim::DofLimit> old_limits = limits ? *limits : std::vector<anim::DofLimit>();
    for (std::size_t k = 0; k < places.size(); ++k) {
        (*dofs)[places[k]] = old_dofs[sorted[k]];
        if (limits && !limits->empty()) (*limits)[places[k]] = old_limits[sorted[k]];
    }
}

// Rotations in the order `order` applies them; translations X, Y, Z (their order means nothing).
void InAxisOrder(math::RotationOrder order, std::vector<anim::Channel>* dofs,
                 std::vector<anim::DofLimit>* limits) {
    const std::array<int, 3> axes = math::AxesOf(order);
    SortChannels([](anim::Channel c) { return anim::IsRotation(c); },
                 [&](anim::Channel c) {
                     return std::find(axes.begin(), axes.end(), anim::AxisOf(c)) - axes.begin();
                 },
                 dofs, limits);
    SortChannels([](anim::Channel c) { return anim::IsTranslation(c); },
                 [](anim::Channel c) { return anim::AxisOf(c); }, dofs, limits);
}

}  // namespace

anim::RawSkeleton WithDofsInAxisOrder(anim::RawSkeleton skeleton) {
    InAxisOrder(skeleton.root_axis_order, &skeleton.root_order, nullptr);
    for (anim::RawBone& bone : skeleton.bones)
        InAxisOrder(bone.axis_order, &bone.dofs, &bone.limits);
    return skeleton;
}

std::string WriteAsf(const anim::RawSkeleton& skeleton, std::optional<double> metres_per_unit,
                     const std::string& documentation) {
    fmt::memory_buffer out;
    auto o = std::back_inserter(out);
    const double length_unit = metres_per_unit ? 0.0254 / *metres_per_unit : skeleton.length_unit;
    fmt::format_to(o, ":version 1.10\n:name {}\n:units\n  mass {}\n  length {}\n  angle {}\n",
                   skeleton.name.empty() ? "VICON" : skeleton.name, skeleton.mass_unit, length_unit,
                   skeleton.angles_in_degrees ? "deg" : "rad");
    fmt::format_to(o, ":documentation\n");
    for (std::size_t begin = 0; begin <= documentation.size();) {
        const std::size_t end = std::min(documentation.find('\n', begin), documentation.size());
        fmt::format_to(o, "  {}\n", documentation.substr(begin, end - begin));
        begin = end + 1;
    }
    fmt::format_to(o, ":root\n   order {}\n   axis {}\n   position {}\n   orientation {}\n",
                   Channels(skeleton.root_order, true), math::ToString(skeleton.root_axis_order),
                   Vec(skeleton.root_position), Vec(skeleton.root_orientation));
    fmt::format_to(o, ":bonedata\n");
    for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
        WriteBone(skeleton.bones[i], static_cast<int>(i) + 1, &out);
    }
    // Each parent (the root first, then bones in file order) with its children, in file order.
    std::vector<std::vector<int>> children(skeleton.bones.size() + 1);
    for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
        children[static_cast<std::size_t>(skeleton.bones[i].parent + 1)].push_back(
            static_cast<int>(i));
    }
    fmt::format_to(o, ":hierarchy\n  begin\n");
    for (std::size_t p = 0; p < children.size(); ++p) {
        if (children[p].empty()) continue;
        fmt::format_to(o, "    {}", p == 0 ? "root" : skeleton.bones[p - 1].name);
        for (int c : children[p]) fmt::format_to(o, " {}", skeleton.bones[c].name);
        fmt::format_to(o, "\n");
    }
    fmt::format_to(o, "  end\n");
    return fmt::to_string(out);
}

}  // namespace mocap::acclaim
