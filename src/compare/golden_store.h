// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// A folder of goldens (`golden check|update --goldens DIR`): each golden is named (NAME, which
// may hold '/' for a subfolder) and is one image, DIR/NAME.png, or a sequence of them,
// DIR/NAME.0042.png numbered by output frame. DIR/goldens.toml holds the thresholds, the
// folder's defaults and any golden's own, which `update` keeps, and what rendered each golden:
//
//   [thresholds]                 # every golden's (each key optional; compare's flags' names)
//   fail = 0.004
//   failpercent = 0.08
//   hardfail = 0.5               # also warn, warnpercent, hardwarn, min_ssim, min_psnr
//
//   [goldens.throw_release]      # written by `golden update`
//   frames = 1
//   renderer = "llvmpipe (LLVM 15.0.6, 256 bits)"
//   gl_version = "4.5 (Core Profile) Mesa 22.3.6"
//   tool = "mocap-render 0.1.0"
//   updated = "2026-12-23T18:02:11Z"
//   [goldens.throw_release.thresholds]   # this golden's own, over the folder's
//   failpercent = 0.2
//
// Updates take an exclusive lock on DIR itself (flock), so that concurrent updates of
// different goldens (a parallel test suite) each keep the others' records.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "compare/compare_input.h"
#include "compare/comparison.h"
#include "core/expected.h"

namespace mocap::compare {

// Thresholds as a file or a command line gives them: each one optional, over another set.
struct ThresholdSettings {
    std::optional<double> fail, fail_percent, hard_fail;
    std::optional<double> warn, warn_percent, hard_warn;
    std::optional<double> min_ssim, min_psnr_db;

    // These, with `base`'s where these have none.
    ThresholdSettings Over(const ThresholdSettings& base) const;
    // As compare options: compare's defaults (fail 0.004, failpercent 0, hardfail 1) where unset,
    // and the warn thresholds the fail ones unless set.
    CompareOptions Resolve() const;
};

// Who rendered a golden.
struct GoldenRecord {
    int frames = 0;
    std::string renderer;    // GL_RENDERER
    std::string gl_version;  // GL_VERSION
    std::string tool;        // "mocap-render 0.1.0"
    std::string updated;     // UTC, ISO 8601
};

struct GoldenConfig {
    ThresholdSettings thresholds;  // its own
    std::optional<GoldenRecord> record;
};

struct GoldenIndex {
    ThresholdSettings thresholds;  // the folder's
    std::map<std::string, GoldenConfig> goldens;

    // The thresholds that apply to `name`: its own over the folder's.
    ThresholdSettings For(const std::string& name) const;
};

// DIR/goldens.toml; an empty index when there is none. kInput errors at FILE:LINE:COL for an
// unknown key, a wrong type or a value out of range.
core::Expected<GoldenIndex> ReadGoldenIndex(const std::string& dir);

// The index as goldens.toml's text.
std::string GoldenIndexText(const GoldenIndex& index);

// kUsage unless `name` is a relative path of plain names (no "..", no '%' or '#', not empty).
core::Expected<void> CheckGoldenName(const std::string& name);

// DIR/NAME.png for one image, DIR/NAME.%04d.png for a sequence.
std::string GoldenPath(const std::string& dir, const std::string& name, bool single);

// The golden's files as a comparison's side: the one image, the sequence, or (none yet) an empty
// sequence.
core::Expected<CompareInput> GoldenInput(const std::string& dir, const std::string& name);

// An exclusive lock (flock) on the folder, held while it lives.
class GoldenLock {
  public:
    static core::Expected<GoldenLock> Acquire(const std::string& dir);
    GoldenLock(GoldenLock&& other) noexcept;
    GoldenLock& operator=(GoldenLock&&) = delete;
    ~GoldenLock();

  private:
    GoldenLock() = default;
    int fd_ = -1;
};

// Whether golden `name`'s files can be replaced by `rendered`'s: its old frames and every target
// are regular files (never a FIFO, a device or a folder). ReplaceGolden checks again.
core::Expected<void> CheckReplaceable(const std::string& dir, const std::string& name,
                                      const CompareInput& rendered);

// Under the lock: replaces golden `name`'s files with `rendered` (files of one folder on the
// same file system, renamed into place; frames the golden had and `rendered` lacks are removed),
// and records `record` in goldens.toml, with `own` (thresholds given to update) over the
// golden's own thresholds. Returns how many of the frames changed (by bytes).
core::Expected<int> ReplaceGolden(const std::string& dir, const std::string& name,
                                  const CompareInput& rendered, const GoldenRecord& record,
                                  const ThresholdSettings& own);

}  // namespace mocap::compare
