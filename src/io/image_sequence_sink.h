// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// ImageSequenceSink: writes each frame to its own file named by a FramePattern (or, for one
// frame, the plain path), through OpenImageIO. A sequence is all or nothing: each frame is
// written to a temporary file beside its name (".NAME.tmp-PID-N.EXT") and only Finish() renames
// them all into place, so a run that fails or is interrupted at frame k leaves no frame of its
// own and every file that was there before it as it was. A frame whose name is a character device
// or FIFO receives its bytes in Finish() (core::CommitStaged).
#pragma once

#include <string>
#include <utility>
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
    ~ImageSequenceSink() override;
    ImageSequenceSink(const ImageSequenceSink&) = delete;
    ImageSequenceSink& operator=(const ImageSequenceSink&) = delete;

    bool wants_linear() const override { return linear_; }
    core::Expected<void> Write(const Frame& frame) override;
    // Puts every staged frame in place, in frame order. If one cannot be (the folder changed
    // during the run), the frames not yet placed are removed, and so are those this call placed
    // under names that were free before it.
    core::Expected<void> Finish() override;
    std::uint64_t bytes_written() const override { return bytes_; }
    std::string Describe() const override;

  private:
    void RemoveStaged(std::size_t from);

    FramePattern pattern_;
    std::vector<std::string> inputs_;
    bool linear_;
    std::uint64_t bytes_ = 0;
    std::vector<std::pair<int, std::string>> staged_;  // frame number, temporary file
};

}  // namespace mocap::io
