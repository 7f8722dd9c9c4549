// The HTML viewer in a real browser: headless Chromium (Debian's `chromium`) opens the page that
// `lidarclust view` writes for the sample frame, with no network. Checks: no console error or
// uncaught exception, a canvas that is not blank, and a click on a table row that selects the
// cluster (the row highlighted, the camera flown to it, the highlight colour on screen), and the
// hover tooltip's numbers. Fails (never skips) when Chromium is missing.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <thread>

#include "chromium_pipe.hpp"
#include "lidarclust/io/kitti_bin.hpp"
#include "lidarclust/pipeline/pipeline.hpp"
#include "lidarclust/viz/html_viewer.hpp"
#include "test_paths.hpp"

namespace lidarclust::viz {
namespace {

using lidarclust::testing::ChromiumPipe;
using nlohmann::json;
using namespace std::chrono_literals;

constexpr int kPanelWidthPx = 340;  // viewer.css #panel width

std::vector<std::uint8_t> DecodeBase64(const std::string& text) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    if (c >= '0' && c <= '9') v = c - '0' + 52;
    if (c == '+') v = 62;
    if (c == '/') v = 63;
    if (v < 0) continue;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

class BrowserViewerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("lidarclust_browser_" + std::to_string(getpid())));
    std::filesystem::create_directories(*dir_);
    const auto scan = lidarclust::testing::SampleDir() / "kitti/velodyne/000008.bin";
    cloud_ = new PointCloud(io::ReadKittiBin(scan).cloud);
    result_ = new PipelineResult(RunPipeline(*cloud_, PresetConfig("default")));
    ViewerOptions options;
    options.title = "lidarclust: 000008";
    WriteViewerHtml(*dir_ / "viewer.html", *cloud_, result_->labels, result_->clusters, options);
  }
  static void TearDownTestSuite() {
    // Kept after a failure: the page, chromium.log and the screenshots tell what went wrong.
    if (::testing::UnitTest::GetInstance()->failed_test_count() == 0) {
      std::error_code ignored;
      std::filesystem::remove_all(*dir_, ignored);
    } else {
      std::printf("browser test files kept in %s\n", dir_->c_str());
    }
    delete result_;
    delete cloud_;
    delete dir_;
  }

  static json Evaluate(ChromiumPipe& chrome, const std::string& session, const std::string& js) {
    const json r =
        chrome.Call("Runtime.evaluate", {{"expression", js}, {"returnByValue", true}}, session);
    if (r.contains("exceptionDetails")) throw std::runtime_error(js + ": " + r.dump());
    return r["result"].value("value", json());
  }

  static bool WaitUntil(ChromiumPipe& chrome, const std::string& session, const std::string& js,
                        std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      if (Evaluate(chrome, session, js) == json(true)) return true;
      std::this_thread::sleep_for(100ms);
    }
    return false;
  }

  static cv::Mat3b Screenshot(ChromiumPipe& chrome, const std::string& session) {
    const json shot = chrome.Call("Page.captureScreenshot", {{"format", "png"}}, session);
    const std::vector<std::uint8_t> png = DecodeBase64(shot["data"].get<std::string>());
    return cv::imdecode(png, cv::IMREAD_COLOR);
  }

  /// Console errors, uncaught exceptions and error log entries among the events.
  static std::vector<std::string> Errors(const ChromiumPipe& chrome) {
    std::vector<std::string> errors;
    for (const auto& e : chrome.events) {
      const std::string method = e.value("method", "");
      if (method == "Runtime.exceptionThrown") errors.push_back(e["params"].dump());
      if (method == "Runtime.consoleAPICalled" && e["params"].value("type", "") == "error") {
        errors.push_back(e["params"]["args"].dump());
      }
      if (method == "Log.entryAdded" && e["params"]["entry"].value("level", "") == "error") {
        errors.push_back(e["params"]["entry"].dump());
      }
    }
    return errors;
  }

  static inline std::filesystem::path* dir_ = nullptr;
  static inline PointCloud* cloud_ = nullptr;
  static inline PipelineResult* result_ = nullptr;
};

TEST_F(BrowserViewerTest, LoadsDrawsAndSelectsAClusterFromTheTable) {
  const auto exe = lidarclust::testing::ChromiumPath();
  ASSERT_TRUE(std::filesystem::exists(exe) && access(exe.c_str(), X_OK) == 0)
      << "Chromium not found at " << exe
      << ": install Debian's `chromium` (scripts/install-deps.sh does) or set "
         "LIDARCLUST_CHROMIUM to a Chromium executable";
  ASSERT_GE(result_->clusters.size(), 4U);

  ChromiumPipe chrome(exe, *dir_ / "profile", *dir_ / "chromium.log");
  const json target = chrome.Call("Target.createTarget", {{"url", "about:blank"}}, "");
  const std::string session =
      chrome.Call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}},
                  "")["sessionId"];
  for (const char* domain : {"Runtime.enable", "Log.enable", "Page.enable"}) {
    chrome.Call(domain, json::object(), session);
  }
  chrome.Call("Emulation.setDeviceMetricsOverride",
              {{"width", 1400}, {"height", 800}, {"deviceScaleFactor", 1}, {"mobile", false}},
              session);
  const std::size_t before_load = chrome.events.size();
  chrome.Call("Page.navigate", {{"url", "file://" + (*dir_ / "viewer.html").string()}}, session);
  chrome.WaitForEvent("Page.loadEventFired", before_load, 120s);
  ASSERT_TRUE(WaitUntil(chrome, session,
                        "!!(window.lidarclustViewer && window.lidarclustViewer.state.ready)", 120s))
      << "the viewer never drew its first frame; chromium log: " << (*dir_ / "chromium.log");
  EXPECT_EQ(Evaluate(chrome, session, "document.querySelectorAll('#clusters tbody tr').length"),
            json(result_->clusters.size()));

  // The canvas shows the scan: many pixels differ from the background, in many colours.
  const cv::Mat3b first = Screenshot(chrome, session);
  cv::imwrite((*dir_ / "loaded.png").string(), first);
  ASSERT_EQ(first.cols, 1400);
  ASSERT_EQ(first.rows, 800);
  const cv::Rect view(0, 0, first.cols - kPanelWidthPx, first.rows);
  std::size_t drawn = 0;
  std::set<std::uint32_t> colors;
  for (int y = view.y; y < view.y + view.height; ++y) {
    for (int x = view.x; x < view.x + view.width; ++x) {
      const cv::Vec3b p = first(y, x);
      if (std::abs(p[0] - 20) + std::abs(p[1] - 15) + std::abs(p[2] - 14) > 30) ++drawn;
      colors.insert((p[0] << 16) | (p[1] << 8) | p[2]);
    }
  }
  EXPECT_GT(drawn, view.area() / 20) << "the WebGL canvas is (nearly) blank";
  EXPECT_GT(colors.size(), 200U);

  // The ground toggle: a real click on its checkbox hides the grey ground points, a second
  // click brings them back.
  auto grey_pixels = [&](const cv::Mat3b& shot) {
    int n = 0;
    for (int y = view.y; y < view.y + view.height; ++y) {
      for (int x = view.x; x < view.x + view.width; ++x) {
        const cv::Vec3b p = shot(y, x);
        n += p[2] > 120 && p[2] < 180 && std::abs(p[2] - p[1]) < 6 && std::abs(p[1] - p[0]) < 6;
      }
    }
    return n;
  };
  auto click = [&](double x, double y) {
    chrome.Call("Input.dispatchMouseEvent", {{"type", "mouseMoved"}, {"x", x}, {"y", y}}, session);
    for (const char* type : {"mousePressed", "mouseReleased"}) {
      chrome.Call("Input.dispatchMouseEvent",
                  {{"type", type}, {"x", x}, {"y", y}, {"button", "left"}, {"clickCount", 1}},
                  session);
    }
  };
  const json box = Evaluate(chrome, session,
                            "(() => { const r = document.getElementById('show-ground')"
                            ".getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height "
                            "/ 2]; })()");
  const int grey_shown = grey_pixels(first);
  EXPECT_GT(grey_shown, 2000) << "the ground (grey in cluster colours) is not on screen";
  const int frames_before = Evaluate(chrome, session, "lidarclustViewer.state.frames");
  click(box[0], box[1]);
  ASSERT_TRUE(WaitUntil(chrome, session,
                        "!document.getElementById('show-ground').checked && "
                        "lidarclustViewer.state.frames > " +
                            std::to_string(frames_before),
                        30s));
  const cv::Mat3b no_ground = Screenshot(chrome, session);
  EXPECT_LT(grey_pixels(no_ground), grey_shown / 10);
  click(box[0], box[1]);
  ASSERT_TRUE(WaitUntil(chrome, session, "document.getElementById('show-ground').checked", 30s));

  // Click the row of cluster 4 (in the sample: a 1,800-point object 19.7 m away, filling a fair
  // part of the view once the camera has flown to it) with real mouse events.
  const json rect = Evaluate(chrome, session,
                             "(() => { const r = document.querySelector('#clusters tbody "
                             "tr[data-id=\"4\"]').getBoundingClientRect(); return [r.x + r.width "
                             "/ 2, r.y + r.height / 2]; })()");
  const double cx = rect[0], cy = rect[1];
  EXPECT_GT(cx, first.cols - kPanelWidthPx);
  click(cx, cy);
  ASSERT_TRUE(WaitUntil(chrome, session,
                        "lidarclustViewer.state.selected === 4 && "
                        "!lidarclustViewer.state.animating",
                        60s));
  EXPECT_EQ(Evaluate(chrome, session,
                     "document.querySelector('#clusters tbody tr[data-id=\"4\"]')"
                     ".classList.contains('selected')"),
            json(true));
  EXPECT_EQ(Evaluate(chrome, session, "document.querySelectorAll('tr.selected').length"), json(1));
  std::this_thread::sleep_for(300ms);  // a frame after the flight ended

  // The camera now looks at the cluster: its centre is near the middle of the view, with the
  // translucent yellow highlight box over it, which was not there before.
  const cv::Mat3b second = Screenshot(chrome, session);
  cv::imwrite((*dir_ / "selected.png").string(), second);
  const json at = Evaluate(chrome, session, "lidarclustViewer.screenOf(4)");
  const cv::Point centre(static_cast<int>(at[0].get<double>()),
                         static_cast<int>(at[1].get<double>()));
  EXPECT_NEAR(centre.x, view.width / 2, view.width / 20);
  EXPECT_NEAR(centre.y, view.height / 2, view.height / 20);
  auto yellowish = [](const cv::Vec3b& p) {  // B, G, R
    return p[2] > 60 && p[1] > 55 && p[0] < 0.6 * p[1] && std::abs(p[2] - p[1]) < 60;
  };
  const cv::Rect around = cv::Rect(centre.x - 30, centre.y - 30, 61, 61) & view;
  int yellow_before = 0, yellow_after = 0;
  for (int y = around.y; y < around.y + around.height; ++y) {
    for (int x = around.x; x < around.x + around.width; ++x) {
      yellow_before += yellowish(first(y, x)) ? 1 : 0;
      yellow_after += yellowish(second(y, x)) ? 1 : 0;
    }
  }
  EXPECT_GT(yellow_after, around.area() / 4) << "no highlight over the selected cluster";
  EXPECT_GT(yellow_after, yellow_before + around.area() / 5);
  std::size_t changed = 0;
  for (int y = view.y; y < view.y + view.height; ++y) {
    for (int x = view.x; x < view.x + view.width; ++x) {
      if (cv::norm(second(y, x), first(y, x), cv::NORM_L1) > 30) ++changed;
    }
  }
  EXPECT_GT(changed, static_cast<std::size_t>(view.area() / 10));

  // Hover the middle of the view: the tooltip names a cluster with its true count and distance.
  chrome.Call("Input.dispatchMouseEvent",
              {{"type", "mouseMoved"}, {"x", view.width / 2}, {"y", view.height / 2}}, session);
  ASSERT_TRUE(WaitUntil(chrome, session, "!document.getElementById('tooltip').hidden", 30s));
  const int hovered = Evaluate(chrome, session, "lidarclustViewer.state.hovered");
  ASSERT_GE(hovered, 0);
  const ClusterInfo& c = result_->clusters[static_cast<std::size_t>(hovered)];
  char expected[128];
  std::snprintf(expected, sizeof expected, "cluster %d · %zu points · %.1f m from the sensor", c.id,
                c.num_points, c.distance_m);
  EXPECT_EQ(Evaluate(chrome, session, "document.getElementById('tooltip').textContent"),
            json(expected));

  // Frame time on this machine's software renderer (reported, not asserted).
  const double ms = Evaluate(chrome, session, "lidarclustViewer.benchmark(30)");
  RecordProperty("swiftshader_ms_per_frame", std::to_string(ms));
  std::printf("viewer: %zu points, %.1f ms per frame (SwiftShader, 1060x800)\n", cloud_->size(),
              ms);

  const auto errors = Errors(chrome);
  EXPECT_TRUE(errors.empty()) << errors.size() << " console errors, first: " << errors.front();
}

}  // namespace
}  // namespace lidarclust::viz
