// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// One clip of a batch at a time, on one GL context kept across them: rendered whole (its video,
// and beside a video a poster still and a contact sheet), or one part of it (--chunk), or its
// parts joined (--join); skipped when its record says it is complete (batch/clip_record.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "batch/clip_list.h"
#include "batch/clip_record.h"
#include "spec/frame_range.h"

namespace mocap::app {

// What one clip came to.
struct ClipResult {
    enum class Status { kRendered, kSkipped, kFailed, kPart };  // kPart: an empty part
    Status status = Status::kFailed;
    std::optional<batch::ClipFacts> facts;
    std::vector<std::string> outputs;  // the files it has (rendered or skipped)
    std::uint64_t bytes = 0;           // their size
    double seconds = 0;                // wall time spent on it in this run
    std::string error;                 // when failed: the one-line error
    int joined_parts = 0;              // --join: the parts its video was joined from
};

// "rendered", "skipped", "failed", "empty part".
std::string_view StatusName(ClipResult::Status status);

// `dir` as a folder: an existing one, or one made now (with its parents); anything else under
// that name is an output error (kOutput). "" is the current folder.
core::Expected<void> MakeFolder(const std::string& dir);

// What each clip is asked for: the whole clip, part `chunk` of it, or its `join` parts joined.
struct BatchMode {
    std::optional<spec::Chunk> chunk;
    int join = 0;
};

class BatchRunner {
  public:
    explicit BatchRunner(const BatchMode& mode);
    ~BatchRunner();
    // Renders (or skips, or joins) the clip; never fails: a failure is the result's error.
    ClipResult Process(batch::BatchClip& clip);

  private:
    class Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mocap::app
