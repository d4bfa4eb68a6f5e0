// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "anim/body_parts.h"

#include <cctype>
#include <span>
#include <vector>

namespace mocap::anim {
namespace {

// Normalized names per part, most specific first.
std::span<const std::string_view> PatternsOf(BodyPart part) {
    switch (part) {
        case BodyPart::kRightHand: {
            static constexpr std::string_view kPatterns[] = {
                "rfingers",        "rightfingersjoint", "rightfingerbase", "righthandindex1",
                "rhand",           "righthand",         "handr",           "bip01rhand",
                "bip001rhand",     "ccbaserhand",       "jhandr",          "rwrist",
                "rightwristjoint", "rightwrist",        "wristr"};
            return kPatterns;
        }
        case BodyPart::kLeftHand: {
            static constexpr std::string_view kPatterns[] = {
                "lfingers",       "leftfingersjoint", "leftfingerbase", "lefthandindex1",
                "lhand",          "lefthand",         "handl",          "bip01lhand",
                "bip001lhand",    "ccbaselhand",      "jhandl",         "lwrist",
                "leftwristjoint", "leftwrist",        "wristl"};
            return kPatterns;
        }
        case BodyPart::kRightFoot: {
            static constexpr std::string_view kPatterns[] = {
                "rtoes", "righttoebase", "righttoe",  "righttoesjoint", "toer",
                "rfoot", "bip01rfoot",   "rightfoot", "rightankle",     "rightanklejoint",
                "footr", "rankle",       "ankler"};
            return kPatterns;
        }
        case BodyPart::kLeftFoot: {
            static constexpr std::string_view kPatterns[] = {
                "ltoes", "lefttoebase", "lefttoe",  "lefttoesjoint", "toel",
                "lfoot", "bip01lfoot",  "leftfoot", "leftankle",     "leftanklejoint",
                "footl", "lankle",      "anklel"};
            return kPatterns;
        }
        case BodyPart::kHead: {
            static constexpr std::string_view kPatterns[] = {
                "head", "bip01head", "ccbasehead", "headjoint", "headtop", "headend", "skull"};
            return kPatterns;
        }
    }
    return {};
}

}  // namespace

std::string_view ToString(BodyPart part) {
    switch (part) {
        case BodyPart::kRightHand:
            return "right hand";
        case BodyPart::kLeftHand:
            return "left hand";
        case BodyPart::kRightFoot:
            return "right foot";
        case BodyPart::kLeftFoot:
            return "left foot";
        case BodyPart::kHead:
            return "head";
    }
    return "?";
}

namespace {

// The name as patterns see it; empty (matching none) for a BVH connector, which is no joint.
std::string MatchedName(std::string_view name) {
    return name.find('>') != std::string_view::npos ? std::string() : NormalizedBoneName(name);
}

}  // namespace

std::string NormalizedBoneName(std::string_view name) {
    if (const auto colon = name.rfind(':'); colon != std::string_view::npos) {
        name.remove_prefix(colon + 1);
    }
    std::string out;
    for (const char c : name) {
        if (c == '_' || c == '-' || c == '.' || c == ' ') continue;
        out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
    return out;
}

bool IsBodyPartName(std::string_view name, BodyPart part) {
    const std::string normalized = MatchedName(name);
    for (const std::string_view pattern : PatternsOf(part)) {
        if (normalized == pattern) return true;
    }
    return false;
}

int FindBodyPart(const Skeleton& skeleton, BodyPart part) {
    std::vector<std::string> names(static_cast<std::size_t>(skeleton.num_bones()));
    for (int b = 1; b < skeleton.num_bones(); ++b) names[b] = MatchedName(skeleton.bone(b).name);
    for (const std::string_view pattern : PatternsOf(part)) {  // the first pattern found wins
        for (int b = 1; b < skeleton.num_bones(); ++b) {
            if (names[b] == pattern) return b;
        }
    }
    return -1;
}

}  // namespace mocap::anim
