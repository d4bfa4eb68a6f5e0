// Copyright (c) 2026 mocap-render authors. MIT licence.
#include "core/html.h"

#include <fmt/format.h>

#include <cctype>

namespace mocap::core {

namespace fs = std::filesystem;

std::string HtmlEscape(std::string_view text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string RelativeUrl(const std::string& path, const fs::path& base) {
    const std::string relative =
        fs::absolute(path).lexically_normal().lexically_relative(base).generic_string();
    std::string url;
    for (unsigned char c : relative) {
        const bool plain =
            std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/';
        url += plain ? std::string(1, static_cast<char>(c)) : fmt::format("%{:02X}", c);
    }
    return url;
}

}  // namespace mocap::core
