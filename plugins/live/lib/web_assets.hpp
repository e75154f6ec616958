// The built-in page (plugins/live/web/: plain HTML, CSS and JavaScript, no build step),
// embedded into the binary at build time so that the page works from the build tree and from
// an install alike; the same files are also installed under share/tether/live/web.
#pragma once

#include <string>

namespace tether::live {

struct WebAsset {
  std::string body;
  std::string content_type;
};

/// The file served at `path` ("/index.html", "/live.js", ...); null when there is none.
const WebAsset* find_web_asset(const std::string& path);

}  // namespace tether::live
