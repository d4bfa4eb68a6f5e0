// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// The metrics module: one small libavfilter graph per pair of pictures,
//   a -> split -> ssim <- split <- b,   and the splits' second outputs -> psnr,
// each filter's output drained from a buffersink for the figures in its metadata. A graph per
// pair costs well under a millisecond against the filters' own work, and needs no
// synchronisation of timestamps across pairs.
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

extern "C" {
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/pixdesc.h>
}

#include "compare/metrics_backend.h"

namespace mocap::compare {
namespace {

struct GraphDeleter {
    void operator()(AVFilterGraph* g) const { avfilter_graph_free(&g); }
};
struct FrameDeleter {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
using Frame = std::unique_ptr<AVFrame, FrameDeleter>;

core::Error Failed(const char* what, int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(code, text, sizeof(text));
    return core::Error(core::ErrorKind::kInternal,
                       fmt::format("libavfilter: {} failed: {}", what, text));
}

core::Expected<AVFilterContext*> Add(AVFilterGraph* graph, const char* filter, const char* name,
                                     const std::string& args = {}) {
    AVFilterContext* ctx = nullptr;
    const int rc =
        avfilter_graph_create_filter(&ctx, avfilter_get_by_name(filter), name,
                                     args.empty() ? nullptr : args.c_str(), nullptr, graph);
    if (rc < 0) return Failed(filter, rc);
    return ctx;
}

std::string SourceArgs(const AVFrame& f) {
    return fmt::format("video_size={}x{}:pix_fmt={}:time_base=1/1:pixel_aspect=1/1", f.width,
                       f.height, f.format);
}

// A reference to `f` at time 0 (both inputs of a filter pair by timestamp).
core::Expected<Frame> AtTimeZero(const AVFrame& f) {
    Frame copy(av_frame_clone(&f));
    if (!copy) return Failed("av_frame_clone", AVERROR(ENOMEM));
    copy->pts = 0;
    av_dict_free(&copy->metadata);  // the filters' figures are to be the only metadata
    return copy;
}

// The number under `key` in the frame's metadata ("inf" for identical pictures).
core::Expected<double> Metadata(const AVFrame& f, const char* key) {
    const AVDictionaryEntry* e = av_dict_get(f.metadata, key, nullptr, 0);
    if (!e) {
        return core::Error(core::ErrorKind::kInternal,
                           fmt::format("libavfilter: no {} in the filter's output", key));
    }
    return std::strtod(e->value, nullptr);
}

struct Graph {
    std::unique_ptr<AVFilterGraph, GraphDeleter> graph;
    AVFilterContext *a = nullptr, *b = nullptr, *ssim_out = nullptr, *psnr_out = nullptr;
};

core::Expected<void> Link(AVFilterContext* from, unsigned out, AVFilterContext* to, unsigned in) {
    const int rc = avfilter_link(from, out, to, in);
    if (rc < 0) return Failed("avfilter_link", rc);
    return {};
}

core::Expected<Graph> Build(const AVFrame& a, const AVFrame& b) {
    Graph g;
    g.graph.reset(avfilter_graph_alloc());
    if (!g.graph) return Failed("avfilter_graph_alloc", AVERROR(ENOMEM));
    AVFilterGraph* graph = g.graph.get();
    MOCAP_ASSIGN_OR_RETURN(g.a, Add(graph, "buffer", "a", SourceArgs(a)));
    MOCAP_ASSIGN_OR_RETURN(g.b, Add(graph, "buffer", "b", SourceArgs(b)));
    MOCAP_ASSIGN_OR_RETURN(AVFilterContext * split_a, Add(graph, "split", "split_a"));
    MOCAP_ASSIGN_OR_RETURN(AVFilterContext * split_b, Add(graph, "split", "split_b"));
    MOCAP_ASSIGN_OR_RETURN(AVFilterContext * ssim, Add(graph, "ssim", "ssim"));
    MOCAP_ASSIGN_OR_RETURN(AVFilterContext * psnr, Add(graph, "psnr", "psnr"));
    MOCAP_ASSIGN_OR_RETURN(g.ssim_out, Add(graph, "buffersink", "ssim_out"));
    MOCAP_ASSIGN_OR_RETURN(g.psnr_out, Add(graph, "buffersink", "psnr_out"));
    MOCAP_TRY(Link(g.a, 0, split_a, 0));
    MOCAP_TRY(Link(g.b, 0, split_b, 0));
    MOCAP_TRY(Link(split_a, 0, ssim, 0));
    MOCAP_TRY(Link(split_b, 0, ssim, 1));
    MOCAP_TRY(Link(split_a, 1, psnr, 0));
    MOCAP_TRY(Link(split_b, 1, psnr, 1));
    MOCAP_TRY(Link(ssim, 0, g.ssim_out, 0));
    MOCAP_TRY(Link(psnr, 0, g.psnr_out, 0));
    const int rc = avfilter_graph_config(graph, nullptr);
    if (rc < 0) return Failed("avfilter_graph_config", rc);
    return g;
}

core::Expected<void> Push(AVFilterContext* source, const AVFrame& f) {
    MOCAP_ASSIGN_OR_RETURN(Frame copy, AtTimeZero(f));
    // Takes the frame's references and resets it; the AVFrame itself stays ours to free.
    int rc = av_buffersrc_add_frame(source, copy.get());
    if (rc >= 0) rc = av_buffersrc_add_frame(source, nullptr);  // end of stream
    if (rc < 0) return Failed("av_buffersrc_add_frame", rc);
    return {};
}

core::Expected<Frame> Pull(AVFilterContext* sink) {
    Frame out(av_frame_alloc());
    if (!out) return Failed("av_frame_alloc", AVERROR(ENOMEM));
    const int rc = av_buffersink_get_frame(sink, out.get());
    if (rc < 0) return Failed("av_buffersink_get_frame", rc);
    return out;
}

core::Expected<PictureScores> Score(const AVFrame& a, const AVFrame& b) {
    MOCAP_ASSIGN_OR_RETURN(Graph g, Build(a, b));
    MOCAP_TRY(Push(g.a, a));
    MOCAP_TRY(Push(g.b, b));
    MOCAP_ASSIGN_OR_RETURN(const Frame ssim, Pull(g.ssim_out));
    MOCAP_ASSIGN_OR_RETURN(const Frame psnr, Pull(g.psnr_out));
    PictureScores s;
    MOCAP_ASSIGN_OR_RETURN(s.ssim, Metadata(*ssim, "lavfi.ssim.All"));
    MOCAP_ASSIGN_OR_RETURN(s.ssim_db, Metadata(*ssim, "lavfi.ssim.dB"));
    MOCAP_ASSIGN_OR_RETURN(s.psnr_db, Metadata(*psnr, "lavfi.psnr.psnr_avg"));
    MOCAP_ASSIGN_OR_RETURN(s.mse, Metadata(*psnr, "lavfi.psnr.mse_avg"));
    if (a.width < kMinSsimSide || a.height < kMinSsimSide) {
        s.ssim = s.ssim_db = std::numeric_limits<double>::quiet_NaN();  // the filter's is noise
    }
    return s;
}

const char* Version() {
    static const std::string version =
        fmt::format("{}.{}.{}", AV_VERSION_MAJOR(avfilter_version()),
                    AV_VERSION_MINOR(avfilter_version()), AV_VERSION_MICRO(avfilter_version()));
    return version.c_str();
}

}  // namespace
}  // namespace mocap::compare

extern "C" __attribute__((visibility("default"))) const mocap::compare::MetricsBackend*
mocap_metrics_backend_v1() {
    static const mocap::compare::MetricsBackend backend = {&mocap::compare::Score,
                                                           &mocap::compare::Version};
    return &backend;
}
