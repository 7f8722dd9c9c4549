#pragma once
/// The HTML viewer's assets, embedded at build time from viewer/ (viewer/embed.cmake).

#include <string_view>

namespace lidarclust::viz::detail {

/// three.js (the parts the viewer uses, defining the global THREE), minified.
[[nodiscard]] std::string_view ThreeJs();
/// The viewer's script (viewer/src/viewer.js).
[[nodiscard]] std::string_view ViewerJs();
/// The viewer's style sheet (viewer/src/viewer.css).
[[nodiscard]] std::string_view ViewerCss();
/// The page template (viewer/src/viewer.html) with @TITLE@, @STYLE@, @DATA@, @THREE@ and
/// @VIEWER@ placeholders.
[[nodiscard]] std::string_view ViewerPage();

}  // namespace lidarclust::viz::detail
