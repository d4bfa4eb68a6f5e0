// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "acclaim/amc_writer.h"

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <vector>

#include "acclaim/tokenizer.h"

namespace mocap::acclaim {
namespace {

constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// Rounds to 1e-10 (degrees, radians or file units: far below capture noise and below 1e-11 m of
// joint position) so that the shortest round-trip form prints what the value means: 1.28836, not
// the 1.2883599999999997 that a quaternion round trip leaves; 0, not -5.1e-14 or -0.
double RoundForPrinting(double v) {
    constexpr double kStep = 1e10;
    if (std::abs(v) >= 1e5) return v;  // already beyond 15 significant digits at this step
    const double r = std::round(v * kStep) / kStep;
    return r == 0.0 ? 0.0 : r;
}

}  // namespace

AmcWriter::AmcWriter(const anim::RawSkeleton& skeleton, const anim::RawMotion& format,
                     std::span<const std::string> extra_comments, Sink sink)
    : skeleton_(skeleton), offsets_(format.layout.offsets), sink_(std::move(sink)) {
    auto out = std::back_inserter(buffer_);
    const char* angle_keyword = format.angles_in_degrees ? ":DEGREES" : ":RADIANS";
    bool wrote_angle = false;
    bool wrote_comments = false;
    auto write_comments = [&] {
        if (wrote_comments) return;
        for (const std::string& c : extra_comments) fmt::format_to(out, "# {}\n", c);
        wrote_comments = true;
    };
    for (const std::string& line : format.header) {
        if (line.front() == ':') {
            write_comments();  // after the input's leading comments, before its keywords
            if (KeywordIs(line, ":degrees") || KeywordIs(line, ":radians")) {
                if (!wrote_angle) fmt::format_to(out, "{}\n", angle_keyword);
                wrote_angle = true;
                continue;
            }
        }
        fmt::format_to(out, "{}\n", line);
    }
    write_comments();
    if (!wrote_angle) fmt::format_to(out, "{}\n", angle_keyword);

    // The input's bone order, then any bone with dofs it did not list, in skeleton order.
    const std::size_t num_bones = skeleton.bones.size() + 1;
    std::vector<bool> listed(num_bones, false);
    for (int i : format.bone_order) {
        if (i >= 0 && static_cast<std::size_t>(i) < num_bones && !listed[i]) {
            order_.push_back(i);
            listed[i] = true;
        }
    }
    for (std::size_t i = 0; i < num_bones; ++i) {
        if (!listed[i]) order_.push_back(static_cast<int>(i));
    }
}

void AmcWriter::WriteFrame(int frame_number, std::span<const double> row) {
    auto out = std::back_inserter(buffer_);
    fmt::format_to(out, "{}\n", frame_number);
    for (const int i : order_) {
        const auto& dofs = i == 0 ? skeleton_.root_order : skeleton_.bones[i - 1].dofs;
        if (dofs.empty()) continue;
        fmt::format_to(
            out, "{}",
            i == 0 ? std::string_view("root") : std::string_view(skeleton_.bones[i - 1].name));
        const double* values = row.data() + offsets_[i];
        for (std::size_t c = 0; c < dofs.size(); ++c) {
            fmt::format_to(out, " {}", RoundForPrinting(values[c]));
        }
        buffer_.push_back('\n');
    }
    if (buffer_.size() >= kChunkBytes) {
        sink_({buffer_.data(), buffer_.size()});
        buffer_.clear();
    }
}

void AmcWriter::Finish() {
    sink_({buffer_.data(), buffer_.size()});
    buffer_.clear();
}

void WriteAmc(const anim::RawSkeleton& skeleton, const anim::RawMotion& motion,
              std::span<const std::string> extra_comments,
              const std::function<void(std::string_view)>& sink) {
    AmcWriter writer(skeleton, motion, extra_comments, sink);
    for (int f = 0; f < motion.num_frames; ++f) {
        writer.WriteFrame(motion.first_frame_number + f, motion.frame(f));
    }
    writer.Finish();
}

}  // namespace mocap::acclaim
