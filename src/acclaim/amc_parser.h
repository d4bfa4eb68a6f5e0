// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Acclaim Motion Capture (AMC) parser: text -> anim::RawMotion, laid out for a RawSkeleton.
//
// The header is `#` comments and `:` keywords (`:FULLY-SPECIFIED`, `:DEGREES`, `:RADIANS`; others
// are ignored). Then each frame is a line holding only its frame number, followed by one line per
// bone: `name v1 v2 ...`, the values in that bone's dof order (root: the :root order). Bones may be
// absent from a frame (their channels stay zero). Without `:DEGREES`/`:RADIANS` the skeleton's
// angle unit applies.
//
// Errors (kInput, located FILE:LINE:COL): an unknown bone, a bone twice in one frame, too few or
// too many values, a value that is not a finite number, a frame number out of sequence, bone data
// before the first frame number, no frames at all, a frame number with no bone lines after it,
// a motion over the limits below, and a text whose last line has no line break (a file cut inside
// a line: "0.55" cut to "0.5" would read as a wrong value; located at the end of the text). A
// last frame that lists fewer bones than the frame before it (a file cut at a line end, as real
// CMU files are) is accepted with a warning in RawMotion::warnings.
#pragma once

#include <string>
#include <string_view>

#include "anim/raw_motion.h"

namespace mocap::acclaim {

// Largest frame count accepted; 10 hours at 120 fps.
inline constexpr int kMaxAmcFrames = 4'320'000;
// Memory bounds, whatever the file claims: at most this many channel values in all (2 GiB of
// doubles; 10 h at 120 fps of the 62-channel CMU skeleton) and this many bone-frames (frames x
// bones, root included; 4 GiB of rotations in the clip built from it; 10 h of 31 bones).
inline constexpr long long kMaxAmcValues = 1ll << 28;
inline constexpr long long kMaxAmcBoneFrames = 1ll << 27;

core::Expected<anim::RawMotion> ParseAmc(std::string_view text, const std::string& filename,
                                         const anim::RawSkeleton& skeleton);

core::Expected<anim::RawMotion> ReadAmcFile(const std::string& path,
                                            const anim::RawSkeleton& skeleton);

}  // namespace mocap::acclaim
