// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ImageSequenceSink: writes each frame to its own file named by a FramePattern (or, for one
// frame, the plain path), through OpenImageIO. Each file is written to a temporary name and
// renamed when complete, so an interrupted run leaves only whole frames.
#pragma once

#include <string>
#include <vector>

#include "io/frame_sink.h"
#include "io/image_file.h"

namespace mocap::io {

class ImageSequenceSink final : public FrameSink {
  public:
    // `inputs`: files no frame may be written over (see core::CheckOutputPath).
    explicit ImageSequenceSink(FramePattern pattern, std::vector<std::string> inputs = {})
        : pattern_(std::move(pattern)),
          inputs_(std::move(inputs)),
          linear_(IsFloatFormat(pattern_.text())) {}

    bool wants_linear() const override { return linear_; }
    core::Expected<void> Write(const Frame& frame) override;
    core::Expected<void> Finish() override { return {}; }
    std::uint64_t bytes_written() const override { return bytes_; }
    std::string Describe() const override;

  private:
    FramePattern pattern_;
    std::vector<std::string> inputs_;
    bool linear_;
    std::uint64_t bytes_ = 0;
};

}  // namespace mocap::io
