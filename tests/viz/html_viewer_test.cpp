#include "lidarclust/viz/html_viewer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "lidarclust/viz/viewer_assets.hpp"

namespace lidarclust::viz {
namespace {

std::string B64(std::string_view text) {
  return Base64({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(B64(""), "");
  EXPECT_EQ(B64("f"), "Zg==");
  EXPECT_EQ(B64("fo"), "Zm8=");
  EXPECT_EQ(B64("foo"), "Zm9v");
  EXPECT_EQ(B64("foob"), "Zm9vYg==");
  EXPECT_EQ(B64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(B64("foobar"), "Zm9vYmFy");
  const std::uint8_t high[] = {0xFF, 0xFE, 0x00};
  EXPECT_EQ(Base64(high), "//4A");
}

PointCloud TwoPoints() {
  PointCloud cloud;
  cloud.points = {{1.5F, -2.0F, 0.25F}, {3.0F, 4.0F, -1.0F}};
  cloud.intensity = {0.1F, 0.9F};
  return cloud;
}

TEST(ViewerData, HoldsThePointsLabelsColoursAndClusters) {
  const PointCloud cloud = TwoPoints();
  ClusterInfo c;
  c.id = 0;
  c.num_points = 1;
  c.distance_m = 2.5F;
  const nlohmann::json data = ViewerData(cloud, {0, kGround}, {c});
  const float xyz[] = {1.5F, -2.0F, 0.25F, 3.0F, 4.0F, -1.0F};
  EXPECT_EQ(data["positions"], Base64({reinterpret_cast<const std::uint8_t*>(xyz), sizeof xyz}));
  const std::int32_t labels[] = {0, kGround};
  EXPECT_EQ(data["labels"], Base64({reinterpret_cast<const std::uint8_t*>(labels), sizeof labels}));
  const Rgb c0 = ClusterColor(0), g = ClusterColor(kGround);
  const std::uint8_t rgb[] = {c0[0], c0[1], c0[2], g[0], g[1], g[2]};
  EXPECT_EQ(data["colors"]["cluster"], Base64(rgb));
  EXPECT_TRUE(data["colors"].contains("reflectance"));
  EXPECT_TRUE(data["colors"].contains("height"));
  EXPECT_EQ(data["clusters"].size(), 1U);
  EXPECT_EQ(data["clusters"][0]["color"], nlohmann::json({c0[0], c0[1], c0[2]}));
  EXPECT_EQ(data["ground_points"], 1);
  EXPECT_EQ(data["unassigned_points"], 0);

  PointCloud no_intensity = cloud;
  no_intensity.intensity.clear();
  EXPECT_FALSE(ViewerData(no_intensity, {0, 0}, {c})["colors"].contains("reflectance"));
  EXPECT_THROW((void)ViewerData(cloud, {0}, {c}), std::invalid_argument);
  c.id = 5;
  EXPECT_THROW((void)ViewerData(cloud, {0, 0}, {c}), std::invalid_argument);
}

TEST(ViewerHtml, IsOneSelfContainedPage) {
  ViewerOptions options;
  options.title = "scan </script><b>&";
  const std::string html = ViewerHtml(TwoPoints(), {kUnassigned, kGround}, {}, options);
  // Every placeholder filled, the assets inside, nothing fetched from elsewhere.
  for (const char* placeholder : {"@TITLE@", "@STYLE@", "@DATA@", "@THREE@", "@VIEWER@"}) {
    EXPECT_EQ(html.find(placeholder), std::string::npos) << placeholder;
  }
  EXPECT_NE(html.find(detail::ThreeJs()), std::string::npos);
  EXPECT_NE(html.find(detail::ViewerJs()), std::string::npos);
  EXPECT_NE(html.find("var THREE="), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  // The title is escaped in <title> and cannot end the data's <script> element.
  EXPECT_NE(html.find("<title>scan &lt;/script&gt;&lt;b&gt;&amp;</title>"), std::string::npos);
  std::size_t scripts = 0;
  for (std::size_t at = html.find("</script>"); at != std::string::npos;
       at = html.find("</script>", at + 1)) {
    ++scripts;
  }
  EXPECT_EQ(scripts, 3U);  // data, three.js, viewer
  EXPECT_NE(html.find(R"("title":"scan <\/script><b>&")"), std::string::npos);
}

}  // namespace
}  // namespace lidarclust::viz
