#pragma once
/// One self-contained HTML file that shows a labelled scan in 3D in any browser, offline: three.js
/// and the viewer's script are embedded, the points travel as base64 Float32 / Int32 / Uint8
/// arrays. Points coloured by cluster, height or reflectance; boxes and centre lines; toggles for
/// ground and unassigned points; a cluster table that flies the camera to a cluster.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lidarclust/core/cluster_summary.hpp"
#include "lidarclust/viz/point_colors.hpp"

namespace lidarclust::viz {

/// What the page says and how it colours.
struct ViewerOptions {
  /// Title of the page and its panel.
  std::string title = "lidarclust";
  /// Colour map ranges for the height and reflectance modes.
  ColorSettings colors;
  /// Height of the ground under the sensor for the range rings, metres.
  float ground_z_m = -1.73F;
};

/// Standard base64 (RFC 4648, with padding) of the bytes.
[[nodiscard]] std::string Base64(std::span<const std::uint8_t> bytes);

/// The data the page reads: positions, labels and per-mode colours as base64 arrays, the
/// clusters with their colours, counts and the title. Throws std::invalid_argument when labels
/// does not match the cloud or clusters[i].id != i.
[[nodiscard]] nlohmann::json ViewerData(const PointCloud& cloud, const Labels& labels,
                                        const std::vector<ClusterInfo>& clusters,
                                        const ViewerOptions& options = {});

/// The whole HTML page (ViewerData embedded; "</" in it escaped so it cannot end its script).
[[nodiscard]] std::string ViewerHtml(const PointCloud& cloud, const Labels& labels,
                                     const std::vector<ClusterInfo>& clusters,
                                     const ViewerOptions& options = {});

/// Writes ViewerHtml to `path` atomically.
void WriteViewerHtml(const std::filesystem::path& path, const PointCloud& cloud,
                     const Labels& labels, const std::vector<ClusterInfo>& clusters,
                     const ViewerOptions& options = {});

}  // namespace lidarclust::viz
