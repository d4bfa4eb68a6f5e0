// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "io/image_sequence_sink.h"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "core/file_io.h"

namespace mocap::io {

ImageSequenceSink::~ImageSequenceSink() { RemoveStaged(0); }

void ImageSequenceSink::RemoveStaged(std::size_t from) {
    for (std::size_t i = from; i < staged_.size(); ++i) unlink(staged_[i].second.c_str());
    staged_.clear();
}

core::Expected<void> ImageSequenceSink::Write(const Frame& frame) {
    const std::string path = pattern_.Path(frame.number);
    MOCAP_ASSIGN_OR_RETURN(const core::OutputTarget target, core::ResolveOutput(path, inputs_));
    MOCAP_ASSIGN_OR_RETURN(std::string temp, linear_ ? StageImage(target, frame.linear)
                                                     : StageImage(target, frame.rgba));
    std::error_code ec;
    const auto size = std::filesystem::file_size(temp, ec);
    if (!ec) bytes_ += size;
    staged_.emplace_back(frame.number, std::move(temp));
    return {};
}

core::Expected<void> ImageSequenceSink::Finish() {
    std::vector<std::string> created;  // names this call filled that were free before it
    for (std::size_t i = 0; i < staged_.size(); ++i) {
        const std::string path = pattern_.Path(staged_[i].first);
        auto target = core::ResolveOutput(path, inputs_);
        auto placed = target ? core::CommitStaged(staged_[i].second, *target)
                             : core::Expected<void>(target.error());
        if (!placed) {
            if (!target) unlink(staged_[i].second.c_str());
            RemoveStaged(i + 1);
            for (const std::string& name : created) unlink(name.c_str());
            return placed.error();
        }
        if (target->kind == core::OutputTarget::Kind::kFile && !target->replaces) {
            created.push_back(target->file);
        }
    }
    staged_.clear();
    return {};
}

std::string ImageSequenceSink::Describe() const {
    return fmt::format("image sequence {} ({})", pattern_.text(),
                       linear_ ? "linear half float" : "8-bit sRGB");
}

}  // namespace mocap::io
