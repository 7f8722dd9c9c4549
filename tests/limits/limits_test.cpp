// Huge clouds: loading, voxel grid, ground, Euclidean clustering and boxes on synthetic scenes
// of millions of points, each size in its own process (limits_probe) so that the peak resident
// memory of one size is not the peak of another. Checks the known answer of the scene (the probe
// exits non-zero otherwise) and that memory grows linearly: the peak bytes per point of the
// larger cloud are at most 10 % above those of the smaller one, and below a fixed bound.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

namespace lidarclust {
namespace {

/// Bytes per point no size may exceed (the figure --max-memory's estimate rests on; see
/// BENCHMARK.md "Limits").
constexpr double kMaxBytesPerPoint = 80.0;

nlohmann::json Probe(std::size_t points) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string command =
      std::string(LIDARCLUST_LIMITS_PROBE) + " " + std::to_string(points) + " " + dir.string();
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {};
  std::string out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
  const int status = pclose(pipe);
  EXPECT_EQ(status, 0) << command << "\n" << out;
  return nlohmann::json::parse(out, nullptr, false);
}

double PeakBytesPerPoint(const nlohmann::json& run) {
  return run.at("peak_rss_bytes").at("boxes").get<double>() / run.at("points").get<double>();
}

void ExpectLinear(std::size_t small, std::size_t large) {
  const nlohmann::json a = Probe(small);
  const nlohmann::json b = Probe(large);
  ASSERT_TRUE(a.is_object() && b.is_object());
  EXPECT_TRUE(a.at("failures").empty()) << a.dump();
  EXPECT_TRUE(b.at("failures").empty()) << b.dump();
  EXPECT_EQ(b.at("clusters"), b.at("tiles"));
  const double per_point_a = PeakBytesPerPoint(a);
  const double per_point_b = PeakBytesPerPoint(b);
  EXPECT_LE(per_point_b, 1.10 * per_point_a) << a.dump() << "\n" << b.dump();
  EXPECT_LE(per_point_b, kMaxBytesPerPoint) << b.dump();
  std::printf("%s\n%s\n", a.dump().c_str(), b.dump().c_str());
}

TEST(Limits, TenMillionPointsUseLinearMemoryAndGiveTheKnownClusters) {
  ExpectLinear(2'500'000, 10'000'000);
}

TEST(Limits, HundredMillionPointsUseLinearMemoryAndGiveTheKnownClusters) {
  ExpectLinear(10'000'000, 100'000'000);
}

}  // namespace
}  // namespace lidarclust
