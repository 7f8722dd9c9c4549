#include "lidarclust/viz/html_viewer.hpp"

#include <bit>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "lidarclust/io/atomic_file.hpp"
#include "lidarclust/pipeline/run_outputs.hpp"
#include "lidarclust/viz/viewer_assets.hpp"

namespace lidarclust::viz {
namespace {

// The page reads the arrays with the browser's typed arrays, which use the machine's byte order:
// little-endian everywhere a browser runs.
static_assert(std::endian::native == std::endian::little, "the viewer data is little-endian");

template <typename T>
std::string Base64Of(const std::vector<T>& values) {
  return Base64({reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(T)});
}

std::string Base64OfColors(const std::vector<Rgb>& colors) {
  static_assert(sizeof(Rgb) == 3);
  return Base64({reinterpret_cast<const std::uint8_t*>(colors.data()), colors.size() * 3});
}

std::string EscapeHtml(std::string_view text) {
  std::string out;
  for (const char c : text) {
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
      default:
        out += c;
    }
  }
  return out;
}

/// JSON safe inside a <script> element: every "</" becomes "<\/" (the same string in JSON).
std::string ScriptSafe(std::string json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += '\\';
  }
  return out;
}

}  // namespace

std::string Base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v =
        (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest > 0) {
    std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    if (rest == 2) v |= std::uint32_t{bytes[i + 1]} << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

nlohmann::json ViewerData(const PointCloud& cloud, const Labels& labels,
                          const std::vector<ClusterInfo>& clusters, const ViewerOptions& options) {
  if (labels.size() != cloud.size()) {
    throw std::invalid_argument("ViewerData: labels must hold one label per point");
  }
  std::vector<float> xyz;
  xyz.reserve(cloud.size() * 3);
  for (const Point3f& p : cloud.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  nlohmann::json colors = {
      {"cluster", Base64OfColors(PointColors(cloud, labels, ColorBy::kCluster))},
      {"height", Base64OfColors(PointColors(cloud, labels, ColorBy::kHeight, options.colors))},
      {"ground", Base64OfColors(PointColors(cloud, labels, ColorBy::kGround))}};
  if (cloud.HasIntensity()) {
    colors["reflectance"] =
        Base64OfColors(PointColors(cloud, labels, ColorBy::kReflectance, options.colors));
  }
  nlohmann::json table = nlohmann::json::array();
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const ClusterInfo& c = clusters[i];
    if (c.id != static_cast<std::int32_t>(i)) {
      throw std::invalid_argument("ViewerData: clusters[i].id must be i");
    }
    const Rgb color = ClusterColor(c.id);
    nlohmann::json row = ClusterJson(c);
    row["color"] = {color[0], color[1], color[2]};
    table.push_back(std::move(row));
  }
  std::size_t ground = 0, unassigned = 0;
  for (const auto label : labels) {
    ground += label == kGround ? 1 : 0;
    unassigned += label == kUnassigned ? 1 : 0;
  }
  // Non-finite numbers are not JSON; a cloud from the readers has none, a hand-made one might.
  for (const auto& p : cloud.points) {
    if (!p.allFinite()) throw std::invalid_argument("ViewerData: a point is not finite");
  }
  return {{"title", options.title},
          {"positions", Base64Of(xyz)},
          {"labels", Base64Of(labels)},
          {"colors", colors},
          {"clusters", table},
          {"ground_points", ground},
          {"unassigned_points", unassigned},
          {"ground_z_m", options.ground_z_m}};
}

std::string ViewerHtml(const PointCloud& cloud, const Labels& labels,
                       const std::vector<ClusterInfo>& clusters, const ViewerOptions& options) {
  const std::string data = ScriptSafe(ViewerData(cloud, labels, clusters, options).dump());
  const std::string title = EscapeHtml(options.title);
  const std::string_view page = detail::ViewerPage();
  std::string html;
  html.reserve(page.size() + data.size() + detail::ThreeJs().size() + detail::ViewerJs().size() +
               detail::ViewerCss().size());
  // One pass over the template: inserted assets are never searched for placeholders.
  std::size_t pos = 0;
  while (pos < page.size()) {
    const std::size_t at = page.find('@', pos);
    if (at == std::string_view::npos) break;
    const std::size_t end = page.find('@', at + 1);
    if (end == std::string_view::npos) break;
    const std::string_view name = page.substr(at + 1, end - at - 1);
    std::string_view value;
    bool known = true;
    if (name == "TITLE") {
      value = title;
    } else if (name == "STYLE") {
      value = detail::ViewerCss();
    } else if (name == "DATA") {
      value = data;
    } else if (name == "THREE") {
      value = detail::ThreeJs();
    } else if (name == "VIEWER") {
      value = detail::ViewerJs();
    } else {
      known = false;
    }
    if (!known) {
      html.append(page.substr(pos, at + 1 - pos));
      pos = at + 1;
      continue;
    }
    html.append(page.substr(pos, at - pos));
    html.append(value);
    pos = end + 1;
  }
  html.append(page.substr(pos));
  return html;
}

void WriteViewerHtml(const std::filesystem::path& path, const PointCloud& cloud,
                     const Labels& labels, const std::vector<ClusterInfo>& clusters,
                     const ViewerOptions& options) {
  io::WriteTextAtomically(path, ViewerHtml(cloud, labels, clusters, options));
}

}  // namespace lidarclust::viz
