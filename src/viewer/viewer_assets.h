// The viewer page's files, compiled into the binary by cmake/embed_assets.cmake from
// src/viewer/web/, so an installed `fieldray view` needs nothing beside it.
#pragma once

#include <string_view>

namespace fieldray::viewer {

struct Asset {
  std::string_view path;  ///< URL path, e.g. "/viewer.js"
  std::string_view contentType;
  std::string_view bytes;
};

/// Every asset; "/" is index.html.
const Asset* assets(int* count);

}  // namespace fieldray::viewer
