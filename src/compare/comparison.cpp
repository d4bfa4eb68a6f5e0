// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "compare/comparison.h"

#include <fmt/format.h>

extern "C" {
#include <libavutil/frame.h>
}

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <memory>

#include "core/file_io.h"
#include "io/image_file.h"
#include "video/ffmpeg_log.h"
#include "video/picture_reader.h"

namespace mocap::compare {
namespace {

// A decoded picture and what owns it: an image file's reader or RGBA frame, or (a video's
// picture) the video's reader, shared.
struct Picture {
    FrameSide side;
    const AVFrame* frame = nullptr;                // what libavfilter scores
    std::optional<core::Image> rgba;               // an image FFmpeg does not read (OIIO's)
    std::unique_ptr<video::PictureReader> reader;  // an image file's, when FFmpeg decodes it
    video::OwnedFrame own_frame;                   // else `rgba` as an RGBA frame
};

// An image file, decoded by FFmpeg as the ffmpeg command would for the metrics (RGB or RGBA as
// stored). What FFmpeg does not read is read by OpenImageIO, whose errors are the ones users
// know (a FIFO, a device, a damaged file or one over the size limits), and scored as RGBA. Two
// image files' statistics read the files with OpenImageIO again (CompareImageFiles), so a file
// FFmpeg reads is never decoded by OpenImageIO here as well.
core::Expected<Picture> OpenFile(const FrameFile& file) {
    Picture p;
    if (auto reader = video::PictureReader::Open(file.path)) {
        auto frame = (*reader)->Next();
        if (frame && *frame) {
            p.reader = std::move(*reader);
            p.frame = *frame;
        }
    }
    if (!p.frame) {
        MOCAP_ASSIGN_OR_RETURN(p.rgba, io::ReadImage(file.path));
        MOCAP_ASSIGN_OR_RETURN(p.own_frame, video::FrameOfRgba(p.rgba->view()));
        p.frame = p.own_frame.get();
    }
    p.side.number = file.number;
    p.side.file = file.path;
    p.side.width = p.frame->width;
    p.side.height = p.frame->height;
    return p;
}

// One side's pictures in order: its files, or its video's pictures.
class Stream {
  public:
    static core::Expected<Stream> Open(const CompareInput& input) {
        Stream s;
        s.input_ = &input;
        if (input.kind == InputKind::kVideo) {
            MOCAP_ASSIGN_OR_RETURN(s.video_, video::PictureReader::Open(input.text));
            if (!s.video_->is_video()) {
                return core::Error(core::ErrorKind::kInput, core::FileLoc{input.text, 0, 0},
                                   "is an image, not a video (expected a video file)");
            }
        }
        return s;
    }

    // The next picture, or nullopt after the last.
    core::Expected<std::optional<Picture>> Next() {
        if (!video_) {
            if (next_ >= input_->files.size()) return std::optional<Picture>();
            MOCAP_ASSIGN_OR_RETURN(Picture p, OpenFile(input_->files[next_]));
            p.side.number = static_cast<int>(next_++);
            return std::optional<Picture>(std::move(p));
        }
        MOCAP_ASSIGN_OR_RETURN(const AVFrame* frame, video_->Next());
        if (!frame) return std::optional<Picture>();
        Picture p;
        p.frame = frame;
        p.side.number = static_cast<int>(next_++);
        p.side.time_s = video_->TimeOf(*frame);
        p.side.width = frame->width;
        p.side.height = frame->height;
        return std::optional<Picture>(std::move(p));
    }

    double frame_rate() const { return video_ ? video_->frame_rate() : 0; }

  private:
    const CompareInput* input_ = nullptr;
    std::unique_ptr<video::PictureReader> video_;
    std::size_t next_ = 0;
};

// The picture as RGBA8: an image file through OpenImageIO (which knows EXR's linear light), a
// video's picture through its colour tags.
core::Expected<core::Image> Rgba(const Picture& p) {
    if (p.rgba) return *p.rgba;
    if (!p.side.file.empty()) return io::ReadImage(p.side.file);
    return video::ToRgba(*p.frame);
}

std::string PixelWhy(const io::CompareResult& r, const io::CompareThresholds& t, bool failed) {
    static const char* kChannels = "RGBA";
    const double hard = failed ? t.hard_fail : t.hard_warn;
    return fmt::format("{} pixels ({:.4g}%) over {:g}, max error {:.4g} at ({}, {}, {}){}",
                       failed ? r.failing_pixels : r.warning_pixels,
                       failed ? r.failing_percent : r.warning_percent, failed ? t.fail : t.warn,
                       r.max_error, r.max_x, r.max_y, kChannels[std::clamp(r.max_channel, 0, 3)],
                       r.max_error > hard ? fmt::format(", over the hard limit {:g}", hard) : "");
}

// Scores a pair of same-size pictures and sets the frame's status and why.
core::Expected<void> ScorePair(const Picture& a, const Picture& b, const CompareOptions& options,
                               FrameResult* r, std::optional<core::Image>* rgba_a,
                               std::optional<core::Image>* rgba_b) {
    if (!a.side.file.empty() && !b.side.file.empty()) {
        MOCAP_ASSIGN_OR_RETURN(r->pixels,
                               io::CompareImageFiles(a.side.file, b.side.file, options.pixels));
    } else {
        MOCAP_ASSIGN_OR_RETURN(*rgba_a, Rgba(a));
        MOCAP_ASSIGN_OR_RETURN(*rgba_b, Rgba(b));
        MOCAP_ASSIGN_OR_RETURN(
            r->pixels, io::ComparePixels((*rgba_a)->view(), (*rgba_b)->view(), options.pixels));
    }
    if (!r->pixels->same_size) {
        r->status = FrameStatus::kSize;
        r->why = "the images differ in channels";
        r->pixels.reset();
        return {};
    }
    MOCAP_ASSIGN_OR_RETURN(const MetricsBackend* metrics, GetMetricsBackend());
    MOCAP_ASSIGN_OR_RETURN(r->scores, metrics->score(*a.frame, *b.frame));
    std::vector<std::string> fails;
    if (!r->pixels->passed) fails.push_back(PixelWhy(*r->pixels, options.pixels, true));
    if (options.min_ssim && std::isfinite(r->scores->ssim) && r->scores->ssim < *options.min_ssim) {
        fails.push_back(fmt::format("SSIM {:.6f} below {:g}", r->scores->ssim, *options.min_ssim));
    }
    if (options.min_psnr_db && !(r->scores->psnr_db >= *options.min_psnr_db)) {
        fails.push_back(
            fmt::format("PSNR {:.2f} dB below {:g}", r->scores->psnr_db, *options.min_psnr_db));
    }
    if (!fails.empty()) {
        r->status = FrameStatus::kFail;
        r->why = fmt::format("{}", fmt::join(fails, "; "));
    } else if (r->pixels->warned) {
        r->status = FrameStatus::kWarn;
        r->why = PixelWhy(*r->pixels, options.pixels, false);
    }
    return {};
}

// Compares one pair (either side may be missing) into a new frame of `c`.
core::Expected<void> ComparePair(const std::optional<Picture>& a, const std::optional<Picture>& b,
                                 double frame_rate, const DifferingFrame& on_differing,
                                 Comparison* c) {
    if (const int signal = core::PendingInterrupt()) {
        return core::Error(core::ErrorKind::kInterrupted,
                           fmt::format("interrupted by {} after {} frames; no report was written",
                                       core::SignalName(signal), c->frames.size()));
    }
    const auto start = std::chrono::steady_clock::now();
    FrameResult r;
    r.index = static_cast<int>(c->frames.size());
    if (a) r.a = a->side;
    if (b) r.b = b->side;
    std::optional<core::Image> rgba_a, rgba_b;
    if (!b) {
        r.status = FrameStatus::kMissing;
        r.why = "not in B";
    } else if (!a) {
        r.status = FrameStatus::kExtra;
        r.why = "in B only";
    } else if (a->side.width != b->side.width || a->side.height != b->side.height) {
        r.status = FrameStatus::kSize;
        r.why = fmt::format("A is {}x{}, B is {}x{}", a->side.width, a->side.height, b->side.width,
                            b->side.height);
    } else {
        MOCAP_TRY(ScorePair(*a, *b, c->options, &r, &rgba_a, &rgba_b));
        const double tolerance = frame_rate > 0 ? 0.25 / frame_rate : 1e-3;  // a quarter frame
        if (std::abs(r.a.time_s - r.b.time_s) > tolerance) {
            r.why = fmt::format("shown at {:.4f} s in A, {:.4f} s in B{}{}", r.a.time_s, r.b.time_s,
                                r.why.empty() ? "" : "; ", r.why);
            r.status = std::max(r.status, FrameStatus::kTime);
        }
        if (r.status != FrameStatus::kPass && r.status != FrameStatus::kSize && on_differing) {
            if (!rgba_a) {
                MOCAP_ASSIGN_OR_RETURN(rgba_a, Rgba(*a));
            }
            if (!rgba_b) {
                MOCAP_ASSIGN_OR_RETURN(rgba_b, Rgba(*b));
            }
            MOCAP_TRY(on_differing(r, *rgba_a, *rgba_b));
        }
    }
    c->status = std::max(c->status, r.status);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    c->frames.push_back(std::move(r));
    return {};
}

// Both inputs are images or sequences: pairs by frame number.
core::Expected<void> PairByNumber(const DifferingFrame& on_differing, Comparison* c) {
    const std::vector<FrameFile>& fa = c->a.files;
    const std::vector<FrameFile>& fb = c->b.files;
    const bool lone = fa.size() == 1 && fb.size() == 1;  // two images: numbers do not matter
    std::size_t i = 0, j = 0;
    while (i < fa.size() || j < fb.size()) {
        const bool take_a =
            i < fa.size() && (j >= fb.size() || lone || fa[i].number <= fb[j].number);
        const bool take_b =
            j < fb.size() && (i >= fa.size() || lone || fb[j].number <= fa[i].number);
        std::optional<Picture> a, b;
        if (take_a) {
            MOCAP_ASSIGN_OR_RETURN(a, OpenFile(fa[i++]));
        }
        if (take_b) {
            MOCAP_ASSIGN_OR_RETURN(b, OpenFile(fb[j++]));
        }
        MOCAP_TRY(ComparePair(a, b, 0, on_differing, c));
    }
    return {};
}

// A video's picture's place at `rate`: the frame its presentation time rounds to.
int SlotOf(const Picture& p, double rate) {
    return static_cast<int>(std::llround(p.side.time_s * rate));
}

// Both inputs are videos: pairs pictures by their place in time at A's frame rate, so that a
// picture one video lacks (a dropped frame: a gap in its timestamps) is reported as missing (or
// extra) and the others still pair.
core::Expected<void> PairByTime(const DifferingFrame& on_differing, Comparison* c) {
    MOCAP_ASSIGN_OR_RETURN(Stream sa, Stream::Open(c->a));
    MOCAP_ASSIGN_OR_RETURN(Stream sb, Stream::Open(c->b));
    const double rate = sa.frame_rate() > 0 ? sa.frame_rate() : sb.frame_rate();
    MOCAP_ASSIGN_OR_RETURN(std::optional<Picture> a, sa.Next());
    MOCAP_ASSIGN_OR_RETURN(std::optional<Picture> b, sb.Next());
    while (a || b) {
        const int slot_a = a ? SlotOf(*a, rate) : INT_MAX;
        const int slot_b = b ? SlotOf(*b, rate) : INT_MAX;
        std::optional<Picture> pa, pb;
        // Each side keeps its own picture number: they differ after a dropped frame, or
        // between two frame rates ("frame 4 / 3").
        if (slot_a <= slot_b) pa = std::move(a);
        if (slot_b <= slot_a) pb = std::move(b);
        MOCAP_TRY(ComparePair(pa, pb, rate, on_differing, c));
        if (pa) {
            MOCAP_ASSIGN_OR_RETURN(a, sa.Next());
        }
        if (pb) {
            MOCAP_ASSIGN_OR_RETURN(b, sb.Next());
        }
    }
    return {};
}

// One input is a video, the other images: pairs the i-th pictures.
core::Expected<void> PairByPosition(const DifferingFrame& on_differing, Comparison* c) {
    MOCAP_ASSIGN_OR_RETURN(Stream sa, Stream::Open(c->a));
    MOCAP_ASSIGN_OR_RETURN(Stream sb, Stream::Open(c->b));
    const double rate = std::max(sa.frame_rate(), sb.frame_rate());
    for (;;) {
        MOCAP_ASSIGN_OR_RETURN(std::optional<Picture> a, sa.Next());
        MOCAP_ASSIGN_OR_RETURN(std::optional<Picture> b, sb.Next());
        if (!a && !b) return {};
        MOCAP_TRY(ComparePair(a, b, rate, on_differing, c));
    }
}

}  // namespace

const char* StatusName(FrameStatus status) {
    switch (status) {
        case FrameStatus::kPass:
            return "pass";
        case FrameStatus::kWarn:
            return "warn";
        case FrameStatus::kFail:
            return "fail";
        case FrameStatus::kTime:
            return "time";
        case FrameStatus::kMissing:
            return "missing";
        case FrameStatus::kExtra:
            return "extra";
        case FrameStatus::kSize:
            return "size";
    }
    return "?";
}

std::string FrameResult::Label() const {
    const std::optional<int> n = a.number ? a.number : b.number;
    if (a.number && b.number && *a.number != *b.number) {
        return fmt::format("frame {} / {}", *a.number, *b.number);
    }
    return n ? fmt::format("frame {}", *n) : "frame";
}

int Comparison::Count(FrameStatus s) const {
    return static_cast<int>(std::count_if(frames.begin(), frames.end(),
                                          [&](const FrameResult& f) { return f.status == s; }));
}

core::Expected<Comparison> Compare(const CompareInput& a, const CompareInput& b,
                                   const CompareOptions& options,
                                   const DifferingFrame& on_differing) {
    video::ConfigureFfmpegLog(false);  // FFmpeg's warnings are kept for errors, not printed
    Comparison c;
    c.a = a;
    c.b = b;
    c.options = options;
    if (a.kind != InputKind::kVideo && b.kind != InputKind::kVideo) {
        MOCAP_TRY(PairByNumber(on_differing, &c));
    } else if (a.kind == InputKind::kVideo && b.kind == InputKind::kVideo) {
        MOCAP_TRY(PairByTime(on_differing, &c));
    } else {
        MOCAP_TRY(PairByPosition(on_differing, &c));
    }
    return c;
}

}  // namespace mocap::compare
