// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Biovision Hierarchy (BVH) reader: text -> the same anim::RawSkeleton and anim::RawMotion the
// Acclaim parsers give, so every command takes a BVH where it takes an ASF and an AMC.
//
// Reads `HIERARCHY` (`ROOT`, `JOINT`, `End Site`, `OFFSET`, `CHANNELS` with 0 to 6 of
// X/Y/Z position and rotation in any order, on any joint) in any layout (braces and keywords on
// lines of their own or not, tabs or spaces, CRLF), then `MOTION`, `Frames: N`,
// `Frame Time: T` and N lines of values. Keywords are case-insensitive; joint names are
// case-sensitive, may hold colons (`mixamorig:RightHand`) and spaces (`Bip01 R Hand`: the words
// up to the line's end or `{`, single-spaced).
//
// How a BVH becomes a skeleton of bones (a bone is a segment that carries one rotation):
//  - a joint J's bone carries its rotations; it runs to its child's OFFSET when it has exactly
//    one child (a joint or an End Site) that has no position channels, else it has length 0
//    and each child with a non-zero OFFSET or position channels hangs from a connector bone
//    `J>CHILD` (`J>End` for an End Site; `J>End2`, ... where a name is taken), which carries
//    the child's position channels (so the child moves with its subtree, and the connector
//    stretches from J to it);
//  - the root is not a bone (as in ASF): each child of the root with a non-zero OFFSET hangs from
//    a connector `ROOT>CHILD`;
//  - channels are applied in the order listed (`Zrotation Xrotation Yrotation` is
//    Rz * Rx * Ry, Y applied first), in degrees, in the parent's frame (no local axes: C = I);
//  - a position channel replaces its axis of the joint's OFFSET (as Blender and three.js read
//    BVH): for the root the OFFSET is then ignored on that axis; for another joint the motion
//    keeps value - OFFSET, since a bone translation is added to where the joint rests.
// A frame line's values land in RawMotion order (root, then bones; a joint's position channels
// on its connector, before its rotations on its own bone).
//
// Up axis: BVH is Y up by convention; a Z-up file (its head above its feet along Z, where their
// names say which joints they are; else a rest pose much taller along Z than along Y; or
// `up = kZ`) is turned to Y up as it is read, by relabelling channels (Z -> Y, Y -> -Z; the
// negated ones have their values negated), so the skeleton stands on the floor.
// Units: BVH states none. The unit guessed is the one of metres, centimetres, millimetres,
// inches and CMU's 1/0.45 inch that makes the rest pose's height nearest 1.7 m (log scale); it
// sets RawSkeleton::length_unit, so --scale still overrides it.
//
// Every failure is an Error (kInput) at FILE:LINE:COL, saying what was expected. The result has
// passed RawSkeleton::Validate().
#pragma once

#include <string>
#include <string_view>

#include "anim/raw_motion.h"
#include "anim/raw_skeleton.h"

namespace mocap::bvh {

enum class UpAxis { kAuto, kY, kZ };

struct BvhClip {
    anim::RawSkeleton skeleton;  // name: the ROOT's; length_unit: the guessed unit; degrees
    anim::RawMotion motion;
    double frame_time_s = 0;  // `Frame Time`, > 0
    bool z_up = false;        // the file was Z up (turned to Y up)
    bool up_guessed = true;   // false when the caller said which axis is up
    std::string unit_name;    // "m", "cm", "mm", "inch", "CMU unit (1/0.45 inch)"
    double rest_height = 0;   // the rest pose's height in file units (what the unit was guessed on)
    int num_joints = 0;       // ROOT and JOINTs, End Sites not counted
    int num_end_sites = 0;
};

core::Expected<BvhClip> ParseBvh(std::string_view text, const std::string& filename,
                                 UpAxis up = UpAxis::kAuto);
// Reads and parses the file at `path` (errors name `path`).
core::Expected<BvhClip> ReadBvhFile(const std::string& path, UpAxis up = UpAxis::kAuto);

// True when `path` ends in `.bvh` (any case).
bool IsBvhPath(std::string_view path);

}  // namespace mocap::bvh
