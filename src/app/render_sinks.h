// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// Where `render` writes: the frame sink for a spec's output path (a video by its extension, an
// image sequence, one image) or a contact sheet, each refusing to overwrite any of the render's
// inputs.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "io/frame_sink.h"
#include "scene/stage.h"
#include "spec/render_spec.h"

namespace mocap::app {

// Every file the render reads, which no output may overwrite.
std::vector<std::string> RenderInputs(const spec::RenderSpec& spec);

// The sink for the output path: a video file by its extension, else an image sequence (a frame
// pattern, or one file for one frame). Checks the output's directory exists.
core::Expected<std::unique_ptr<io::FrameSink>> OpenSink(const spec::RenderSpec& spec, double fps,
                                                        int frame_count);

// A contact sheet of the spec's COLSxROWS tiles evenly spaced over `range` (or of the frames at
// the output times `at_s`), each captioned with its output frame and times; fills `picks` with
// the frames to render, in tile order.
core::Expected<std::unique_ptr<io::FrameSink>> OpenContactSheet(const spec::RenderSpec& spec,
                                                                const scene::Stage& stage,
                                                                const spec::FrameRange& range,
                                                                std::vector<int>* picks);

}  // namespace mocap::app
