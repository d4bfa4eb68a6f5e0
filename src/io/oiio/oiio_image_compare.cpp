// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// compare and --diff, read in strips of rows (RowReader): memory is a few rows of each image
// (and, for --diff, the 8-bit difference image), whatever the images' size.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <vector>

#include "core/image.h"
#include "io/oiio/oiio_backend.h"

namespace mocap::io::oiio {
namespace {

// The two inputs, opened; `same` is false when their sizes or channel counts differ.
struct Pair {
    std::unique_ptr<RowReader> a, b;
    bool same = true;
};

core::Expected<Pair> OpenPair(const std::string& a, const std::string& b) {
    Pair p;
    MOCAP_ASSIGN_OR_RETURN(p.a, RowReader::Open(a));
    MOCAP_ASSIGN_OR_RETURN(p.b, RowReader::Open(b));
    p.same = p.a->width() == p.b->width() && p.a->height() == p.b->height() &&
             p.a->channels() == p.b->channels();
    return p;
}

// Calls `strip` with each strip of rows of both images, wrapped as ImageBufs whose y origin is
// the strip's first row (so ImageBufAlgo reports image coordinates).
core::Expected<void> ForEachStrip(
    Pair& p,
    const std::function<void(int y0, const OIIO::ImageBuf&, const OIIO::ImageBuf&)>& strip) {
    const int w = p.a->width(), h = p.a->height(), n = p.a->channels();
    // Strips that start on both files' strip boundaries (tile heights, or 32 rows).
    const int ra = p.a->strip_rows(), rb = p.b->strip_rows();
    const int rows = std::lcm(ra, rb) > 1024 ? 0 : std::lcm(ra, rb);
    if (rows == 0) {
        return core::Error(core::ErrorKind::kInput, "the images' tiles do not line up");
    }
    std::vector<float> fa(static_cast<std::size_t>(rows) * w * n);
    std::vector<float> fb(fa.size());
    for (int y0 = 0; y0 < h; y0 += rows) {
        const int y1 = std::min(h, y0 + rows);
        for (int y = y0; y < y1; y += ra) {
            MOCAP_TRY(p.a->Read(y, std::min(y1, y + ra),
                                fa.data() + static_cast<std::size_t>(y - y0) * w * n));
        }
        for (int y = y0; y < y1; y += rb) {
            MOCAP_TRY(p.b->Read(y, std::min(y1, y + rb),
                                fb.data() + static_cast<std::size_t>(y - y0) * w * n));
        }
        OIIO::ImageSpec spec(w, y1 - y0, n, OIIO::TypeDesc::FLOAT);
        spec.y = y0;
        const OIIO::ImageBuf ia(spec, fa.data()), ib(spec, fb.data());
        strip(y0, ia, ib);
    }
    return {};
}

// The statistics of a comparison summed strip by strip (errors weighted by each strip's size).
struct Totals {
    double sum = 0, sum_sq = 0, values = 0;
    bool first = true;

    void Add(const OIIO::ImageBuf& ia, const OIIO::ImageBuf& ib, const CompareThresholds& t,
             CompareResult* r) {
        const auto c = OIIO::ImageBufAlgo::compare(ia, ib, static_cast<float>(t.fail),
                                                   static_cast<float>(t.warn));
        const double n = static_cast<double>(ia.spec().image_pixels()) * ia.spec().nchannels;
        sum += c.meanerror * n;
        sum_sq += c.rms_error * c.rms_error * n;
        values += n;
        if (first || c.maxerror > r->max_error) {
            r->max_error = c.maxerror;
            r->max_x = c.maxx;
            r->max_y = c.maxy;
            r->max_channel = c.maxc;
        }
        first = false;
        r->failing_pixels += static_cast<long long>(c.nfail);
        r->warning_pixels += static_cast<long long>(c.nwarn);
    }

    void Finish(const CompareThresholds& t, CompareResult* r) const {
        r->mean_error = values > 0 ? sum / values : 0;
        r->rms_error = values > 0 ? std::sqrt(sum_sq / values) : 0;
        r->psnr = r->rms_error > 0 ? 20.0 * std::log10(1.0 / r->rms_error)
                                   : std::numeric_limits<double>::infinity();
        const double pixels = static_cast<double>(r->width) * r->height;
        r->failing_percent = pixels > 0 ? 100.0 * r->failing_pixels / pixels : 0.0;
        r->warning_percent = pixels > 0 ? 100.0 * r->warning_pixels / pixels : 0.0;
        r->passed = r->failing_percent <= t.fail_percent && r->max_error <= t.hard_fail;
        r->warned = r->warning_percent > t.warn_percent || r->max_error > t.hard_warn;
    }
};

}  // namespace

core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& t) {
    const QuietStderr quiet;
    MOCAP_ASSIGN_OR_RETURN(Pair p, OpenPair(a, b));
    CompareResult r;
    r.width = p.a->width();
    r.height = p.a->height();
    if (!p.same) {
        r.same_size = false;
        return r;
    }
    Totals totals;
    MOCAP_TRY(ForEachStrip(p, [&](int, const OIIO::ImageBuf& ia, const OIIO::ImageBuf& ib) {
        totals.Add(ia, ib, t, &r);
    }));
    totals.Finish(t, &r);
    return r;
}

core::Expected<CompareResult> ComparePixels(const core::ImageView& a, const core::ImageView& b,
                                            const CompareThresholds& t) {
    CompareResult r;
    r.width = a.width;
    r.height = a.height;
    if (a.width != b.width || a.height != b.height) {
        r.same_size = false;
        return r;
    }
    const OIIO::ImageSpec spec(a.width, a.height, 4, OIIO::TypeDesc::UINT8);
    // ImageBuf wraps the caller's pixels read-only here: compare never writes its inputs.
    const OIIO::ImageBuf ia(spec, const_cast<std::uint8_t*>(a.pixels), OIIO::AutoStride, a.stride);
    const OIIO::ImageBuf ib(spec, const_cast<std::uint8_t*>(b.pixels), OIIO::AutoStride, b.stride);
    Totals totals;
    totals.Add(ia, ib, t, &r);
    totals.Finish(t, &r);
    return r;
}

core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain) {
    core::Image image;
    {
        const QuietStderr quiet;
        MOCAP_ASSIGN_OR_RETURN(Pair p, OpenPair(a, b));
        if (!p.same) {
            return core::Error(core::ErrorKind::kInput, core::FileLoc{b, 0, 0},
                               fmt::format("differs in size or channels from '{}' (expected the "
                                           "same size for --diff)",
                                           a));
        }
        const int w = p.a->width(), n = p.a->channels();
        image = core::Image(w, p.a->height());
        MOCAP_TRY(ForEachStrip(p, [&](int y0, const OIIO::ImageBuf& ia, const OIIO::ImageBuf& ib) {
            const int rows = ia.spec().height;
            const std::size_t count = static_cast<std::size_t>(w) * rows;
            for (std::size_t i = 0; i < count; ++i) {
                std::uint8_t* px = image.data() + (static_cast<std::size_t>(y0) * w + i) * 4;
                const float* pa = static_cast<const float*>(ia.localpixels()) + i * n;
                const float* pb = static_cast<const float*>(ib.localpixels()) + i * n;
                for (int ch = 0; ch < 3; ++ch) {
                    const int c = std::min(ch, n - 1);
                    const float v = std::abs(pa[c] - pb[c]) * gain;
                    px[ch] = static_cast<std::uint8_t>(
                        std::lround(std::clamp(std::isnan(v) ? 1.0f : v, 0.0f, 1.0f) * 255));
                }
                px[3] = 255;
            }
        }));
    }
    return WriteImage(out, image.view());
}

}  // namespace mocap::io::oiio
