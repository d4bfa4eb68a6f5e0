// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// What the static HTML pages (the batch gallery, the comparison report) need to put text and
// file links into a page safely.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mocap::core {

// Text for HTML content and attribute values (& < > " ' escaped).
std::string HtmlEscape(std::string_view text);

// `path` as a relative URL from the folder `base`: each byte outside the unreserved set
// percent-encoded, the slashes kept (so any file name works from file://).
std::string RelativeUrl(const std::string& path, const std::filesystem::path& base);

}  // namespace mocap::core
