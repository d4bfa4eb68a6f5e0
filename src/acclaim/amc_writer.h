// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// AMC writer: anim::RawMotion -> AMC text, the inverse of ParseAmc. Writes the motion's header
// lines (the input's `#` comments and `:` keywords, with the angle keyword set to the motion's
// unit), then `extra_comments` as `# ` lines, then each frame: its number and one line per bone
// with dofs, in the input's bone order (RawMotion::bone_order), values in dof order. Values are
// rounded to 1e-10 and printed in the shortest form that reads back as that double: far below
// capture noise, while values that came from a file print as they were (1.28836, not
// 1.2883599999999997; 0, not -5.1e-14).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "anim/raw_motion.h"

namespace mocap::acclaim {

// Text is handed to `sink` in chunks of about 1 MiB, so memory stays flat in the clip length.
void WriteAmc(const anim::RawSkeleton& skeleton, const anim::RawMotion& motion,
              std::span<const std::string> extra_comments,
              const std::function<void(std::string_view)>& sink);

}  // namespace mocap::acclaim
