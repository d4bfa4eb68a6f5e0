// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// What makes a batch resumable: beside each finished output, a record (a sidecar,
// OUTPUT.batch.json) of the fingerprint it was made from (SHA-256 of the tool's version, the
// settings as asked and every input file's bytes) and of the files it wrote, with their sizes.
// Outputs are written under temporary names and renamed into place (core/file_io.h), and the record
// last, so a clip whose record is there, matches and lists files that are all there at their sizes
// is complete; anything else (a crash, SIGKILL, preemption at any moment) is redone from the start.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/expected.h"
#include "spec/render_spec.h"

namespace mocap::batch {

// The facts a gallery shows about a clip.
struct ClipFacts {
    int frames = 0;       // output frames
    int first_frame = 0;  // the first of them (an output frame number)
    double fps = 0;
    int width = 0, height = 0;
    double duration_s = 0;      // output seconds
    double source_seconds = 0;  // the first actor's clip
    std::string source;         // "01.asf + 01_01.amc", or "walk.bvh"
    std::string warp;           // "speed 0.5", "none"
    double render_seconds = 0;  // wall time it took
};

struct ClipRecord {
    std::string fingerprint;           // hex SHA-256 (Fingerprint)
    std::vector<std::string> outputs;  // the files written: paths as the spec names them
    ClipFacts facts;
};

// The sidecar's path for `output`: OUTPUT.batch.json.
std::string RecordPath(const std::string& output);

// The fingerprint of rendering `spec`, asked as `asked` (text that says everything the spec was
// made from: settings tables, flags, the part of a chunked render): SHA-256 over this tool's
// version, `asked`, and the bytes of each actor's files and of the sky and floor images.
// Fails (kInput) when an input cannot be read.
core::Expected<std::string> Fingerprint(const spec::RenderSpec& spec, std::string_view asked);

// The record of `output` when it is complete (see the top) and made from `fingerprint`.
std::optional<ClipRecord> CompleteRecord(const std::string& output, std::string_view fingerprint);

// Checks that the record of `output` may be written: it is absent or a regular file (never a
// link, FIFO or device: a record is this tool's own file), and none of `inputs`.
core::Expected<void> CheckRecordPath(const std::string& output,
                                     std::span<const std::string> inputs);

// Writes the record, with each output's current size, beside `output` (atomically).
core::Expected<void> WriteRecord(const std::string& output, const ClipRecord& record);

// Before a clip is redone: its record goes (so that a crash from here on leaves none), and so do
// the temporary files a killed run of it left beside `files`, every file it writes, its record
// included (".NAME.tmp-PID-N" files of processes not running on this machine; nothing else).
void ForgetClip(const std::string& output, const std::vector<std::string>& files);

}  // namespace mocap::batch
