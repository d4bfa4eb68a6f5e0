// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Acclaim Skeleton File (ASF) parser: text -> anim::RawSkeleton, in the file's own units.
//
// Reads `:version`, `:name`, `:units` (mass and length as numbers or words: `length m`, `cm`,
// `mm`, `in`, `ft` set length_unit to the same scale, a mass word is accepted and ignored; angle
// deg|rad), `:documentation` (skipped), `:root` (order, axis, position, orientation), `:bonedata`
// (begin/end blocks with id, name, direction, length, axis X Y Z ORDER, dof, limits over any number
// of lines with inf allowed, bodymass, cofmass) and `:hierarchy` (begin, `parent child...` lines,
// end). Unknown sections (`:skin`, ...) are skipped. Keywords are case-insensitive; bone names
// are case-sensitive. Comments (#), CRLF, tabs, trailing spaces and exponent notation are
// accepted.
//
// Every failure is an Error (kInput) located at the offending token: FILE:LINE:COL, what is wrong
// and what was expected. The result has passed RawSkeleton::Validate().
#pragma once

#include <string>
#include <string_view>

#include "anim/raw_skeleton.h"

namespace mocap::acclaim {

core::Expected<anim::RawSkeleton> ParseAsf(std::string_view text, const std::string& filename);

// Reads and parses the file at `path` (errors name `path`).
core::Expected<anim::RawSkeleton> ReadAsfFile(const std::string& path);

}  // namespace mocap::acclaim
