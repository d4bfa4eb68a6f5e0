// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <cmath>

#include "core/image.h"
#include "io/oiio/oiio_backend.h"

namespace mocap::io::oiio {
namespace {

core::Expected<OIIO::ImageBuf> Load(const std::string& path) {
    const QuietStderr quiet;
    OIIO::ImageBuf buf;
    MOCAP_TRY(OpenImage(&buf, path, kMaxReadPixels));
    if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) {
        return core::Error(core::ErrorKind::kInput, core::FileLoc{path, 0, 0},
                           fmt::format("cannot read the image: {}", OneLine(buf.geterror())));
    }
    return buf;
}

}  // namespace

core::Expected<CompareResult> CompareImageFiles(const std::string& a, const std::string& b,
                                                const CompareThresholds& t) {
    MOCAP_ASSIGN_OR_RETURN(const OIIO::ImageBuf ia, Load(a));
    MOCAP_ASSIGN_OR_RETURN(const OIIO::ImageBuf ib, Load(b));
    CompareResult r;
    r.width = ia.spec().width;
    r.height = ia.spec().height;
    if (ia.spec().width != ib.spec().width || ia.spec().height != ib.spec().height ||
        ia.spec().nchannels != ib.spec().nchannels) {
        r.same_size = false;
        return r;
    }
    const auto c =
        OIIO::ImageBufAlgo::compare(ia, ib, static_cast<float>(t.fail), static_cast<float>(t.fail));
    r.mean_error = c.meanerror;
    r.rms_error = c.rms_error;
    r.psnr = c.PSNR;
    r.max_error = c.maxerror;
    r.max_x = c.maxx;
    r.max_y = c.maxy;
    r.max_channel = c.maxc;
    r.failing_pixels = static_cast<long long>(c.nfail);
    const double pixels = static_cast<double>(r.width) * r.height;
    r.failing_percent = pixels > 0 ? 100.0 * r.failing_pixels / pixels : 0.0;
    r.passed = r.failing_percent <= t.fail_percent && r.max_error <= t.hard_fail;
    return r;
}

core::Expected<void> WriteDiffImage(const std::string& a, const std::string& b,
                                    const std::string& out, float gain) {
    MOCAP_ASSIGN_OR_RETURN(const OIIO::ImageBuf ia, Load(a));
    MOCAP_ASSIGN_OR_RETURN(const OIIO::ImageBuf ib, Load(b));
    OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(ia, ib);
    diff = OIIO::ImageBufAlgo::mul(diff, gain);
    const int w = diff.spec().width, h = diff.spec().height, n = diff.spec().nchannels;
    std::vector<float> px(static_cast<std::size_t>(w) * h * n);
    diff.get_pixels(diff.roi(), OIIO::TypeDesc::FLOAT, px.data());
    core::Image image(w, h);
    for (std::size_t i = 0; i < static_cast<std::size_t>(w) * h; ++i) {
        for (int ch = 0; ch < 3; ++ch) {
            const float v = px[i * n + std::min(ch, n - 1)];
            image.data()[i * 4 + ch] =
                static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255));
        }
        image.data()[i * 4 + 3] = 255;
    }
    return WriteImage(out, image.view());
}

}  // namespace mocap::io::oiio
