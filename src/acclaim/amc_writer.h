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

#include <fmt/format.h>

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "anim/raw_motion.h"

namespace mocap::acclaim {

// Streams a motion one frame at a time, so memory stays flat in the clip length: text is handed
// to `sink` in chunks of about 1 MiB. The skeleton must outlive the writer.
class AmcWriter {
  public:
    using Sink = std::function<void(std::string_view)>;

    // Writes the header: `format`'s header lines, angle unit and bone order (its frames are not
    // read), then `extra_comments`.
    AmcWriter(const anim::RawSkeleton& skeleton, const anim::RawMotion& format,
              std::span<const std::string> extra_comments, Sink sink);

    // One frame: its number, then `row` (format.layout.channels_per_frame values).
    void WriteFrame(int frame_number, std::span<const double> row);

    // Hands the rest of the text to the sink. Call once, last.
    void Finish();

  private:
    const anim::RawSkeleton& skeleton_;
    std::vector<int> offsets_;  // per file bone index (0 = root), into a row
    std::vector<int> order_;    // file bone indices in the order each frame lists them
    Sink sink_;
    fmt::memory_buffer buffer_;
};

// The whole of `motion`, through AmcWriter.
void WriteAmc(const anim::RawSkeleton& skeleton, const anim::RawMotion& motion,
              std::span<const std::string> extra_comments,
              const std::function<void(std::string_view)>& sink);

}  // namespace mocap::acclaim
