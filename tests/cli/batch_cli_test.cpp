// `lidarclust batch` end to end: killed with SIGKILL (once after a frame, then again and again at
// seeded random moments) and run again, it ends with exactly the files of an uninterrupted run;
// shards together cover every frame once; many processes on one folder leave every file whole.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "lidarclust/io/atomic_file.hpp"
#include "test_paths.hpp"

namespace lidarclust {
namespace {

namespace fs = std::filesystem;

const char* const kFrames[] = {"000000", "000001", "000002", "000003", "000004", "000005"};

fs::path Input() { return testing::SharedDataDir() / "semantickitti/00"; }

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lidarclust_batch_cli_" + name);
  fs::remove_all(dir);
  return dir;
}

/// Runs `lidarclust batch INPUT --out OUT ARGS...` and returns its exit code (-1: signalled).
int Batch(const fs::path& out, const std::vector<std::string>& args, pid_t* started = nullptr) {
  std::vector<std::string> argv = {testing::CliPath().string(),
                                   "batch",
                                   Input().string(),
                                   "--out",
                                   out.string(),
                                   "--no-indices",
                                   "--no-progress"};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> c_argv;
    for (auto& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::execv(c_argv[0], c_argv.data());
    _exit(127);
  }
  if (started != nullptr) {
    *started = pid;
    return 0;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The deterministic outputs of every frame (.pred and the cluster tables), by file name.
std::map<std::string, std::string> Outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const char* frame : kFrames) {
    for (const char* suffix : {".pred", ".clusters.csv", ".clusters.json"}) {
      const fs::path p = dir / (std::string(frame) + suffix);
      files[p.filename().string()] = fs::exists(p) ? io::ReadWholeFile(p) : "<missing>";
    }
    EXPECT_TRUE(fs::exists(dir / (std::string(frame) + ".metrics.json"))) << frame;
    EXPECT_TRUE(fs::exists(dir / (std::string(frame) + ".timing.json"))) << frame;
  }
  return files;
}

std::size_t DoneMarkers(const fs::path& dir) {
  std::size_t n = 0;
  for (const char* frame : kFrames) n += fs::exists(dir / (std::string(frame) + ".done")) ? 1 : 0;
  return n;
}

/// The output files that exist, by name, without the missing ones (no expectations).
std::map<std::string, std::string> PresentOutputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const char* frame : kFrames) {
    for (const char* suffix : {".pred", ".clusters.csv", ".clusters.json"}) {
      const fs::path p = dir / (std::string(frame) + suffix);
      if (fs::exists(p)) files[p.filename().string()] = io::ReadWholeFile(p);
    }
  }
  return files;
}

/// Files left under temporary names (`<name>.tmp-<pid>`).
std::size_t Temporaries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    n += entry.path().filename().string().find(".tmp-") != std::string::npos ? 1 : 0;
  }
  return n;
}

/// Waits for a started batch; true when it was killed by a signal.
bool WaitKilled(pid_t child) {
  int status = 0;
  EXPECT_EQ(waitpid(child, &status, 0), child);
  return WIFSIGNALED(status);
}

TEST(CliBatch, KilledRunResumesToTheFilesOfAnUninterruptedRun) {
  const fs::path reference = FreshDir("reference");
  ASSERT_EQ(Batch(reference, {"--threads", "1"}), 0);
  EXPECT_EQ(DoneMarkers(reference), 6U);

  const fs::path out = FreshDir("killed");
  pid_t child = 0;
  (void)Batch(out, {"--threads", "1"}, &child);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (DoneMarkers(out) < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(kill(child, SIGKILL), 0);
  ASSERT_TRUE(WaitKilled(child)) << "the batch finished before it was killed";
  const std::size_t done = DoneMarkers(out);
  ASSERT_GE(done, 1U);
  ASSERT_LT(done, 6U);

  ASSERT_EQ(Batch(out, {"--threads", "2"}), 0);
  EXPECT_EQ(DoneMarkers(out), 6U);
  EXPECT_EQ(Outputs(out), Outputs(reference));
  EXPECT_EQ(Temporaries(out), 0U);
  const auto summary = nlohmann::json::parse(io::ReadWholeFile(out / "summary.json"));
  EXPECT_EQ(summary.at("skipped").size(), done);
  EXPECT_EQ(summary.at("written").size(), 6U - done);
}

TEST(CliBatch, KilledAtRandomMomentsAgainAndAgainItResumesToTheSameFiles) {
  const fs::path reference = FreshDir("random_kill_reference");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(Batch(reference, {"--threads", "2"}), 0);
  const auto full_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                           std::chrono::steady_clock::now() - start)
                           .count();
  const auto want = Outputs(reference);

  // Seeded kill delays between 0 and the length of an uninterrupted run: some kills land
  // during the start-up, some mid-frame, some between two frames' files.
  // Each delay is drawn up to the time the frames still missing took in that run, so that
  // a machine slower or faster than usual still gets kills mid-run.
  std::mt19937 random(20261215);
  std::uniform_real_distribution<double> share(0.0, 1.0);
  const fs::path out = FreshDir("random_kill");
  int killed_mid_run = 0;
  for (int round = 0; round < 8 && DoneMarkers(out) < 6; ++round) {
    const double missing = static_cast<double>(6 - DoneMarkers(out)) / 6.0;
    const auto delay_ms = static_cast<long>(share(random) * missing * static_cast<double>(full_ms));
    pid_t child = 0;
    (void)Batch(out, {"--threads", round % 2 == 0 ? "2" : "1"}, &child);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(child, SIGKILL);
    const bool killed = WaitKilled(child);
    const std::size_t done = DoneMarkers(out);
    killed_mid_run += killed && done < 6 ? 1 : 0;
    // Whatever the moment, every file under its final name is whole and right.
    for (const auto& [name, bytes] : PresentOutputs(out)) {
      EXPECT_EQ(bytes, want.at(name)) << name << " after kill " << round;
    }
  }
  EXPECT_GE(killed_mid_run, 3);
  ASSERT_EQ(Batch(out, {"--threads", "2"}), 0);
  EXPECT_EQ(DoneMarkers(out), 6U);
  EXPECT_EQ(Outputs(out), want);
  EXPECT_EQ(Temporaries(out), 0U);
}

TEST(CliBatch, ManyProcessesAndThreadsOnOneFolderLeaveEveryFileWhole) {
  const fs::path reference = FreshDir("many_reference");
  ASSERT_EQ(Batch(reference, {"--threads", "1"}), 0);
  const fs::path out = FreshDir("many");
  // Four shards and four whole runs over the same frames at once, each with two threads,
  // started at staggered moments so that some start while others are writing (a starting run
  // must not take a running one's temporary files for a killed run's leftovers).
  std::vector<pid_t> children;
  int k = 0;
  for (const char* shard : {"0/1", "0/4", "1/4", "0/1", "2/4", "3/4", "0/1", "0/1"}) {
    pid_t child = 0;
    (void)Batch(out, {"--shard", shard, "--threads", "2"}, &child);
    children.push_back(child);
    std::this_thread::sleep_for(std::chrono::milliseconds(40 + 30 * (k++ % 3)));
  }
  for (const pid_t child : children) {
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  EXPECT_EQ(DoneMarkers(out), 6U);
  EXPECT_EQ(Outputs(out), Outputs(reference));
  EXPECT_EQ(Temporaries(out), 0U);
  for (const char* frame : kFrames) {
    const auto done =
        nlohmann::json::parse(io::ReadWholeFile(out / (std::string(frame) + ".done")));
    EXPECT_EQ(done.at("frame"), frame);
  }
}

TEST(CliBatch, ShardsCoverEveryFrameOnceInOneFolder) {
  const fs::path reference = FreshDir("shard_reference");
  ASSERT_EQ(Batch(reference, {"--threads", "2"}), 0);
  const fs::path out = FreshDir("shards");
  std::multiset<std::string> written;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(Batch(out, {"--shard", std::to_string(i) + "/4"}), 0);
    const auto summary = nlohmann::json::parse(
        io::ReadWholeFile(out / ("summary.shard-" + std::to_string(i) + "-of-4.json")));
    for (const auto& f : summary.at("written")) written.insert(f.get<std::string>());
    EXPECT_TRUE(summary.at("skipped").empty());
  }
  EXPECT_EQ(written, std::multiset<std::string>(std::begin(kFrames), std::end(kFrames)));
  EXPECT_EQ(Outputs(out), Outputs(reference));
}

TEST(CliBatch, BadShardOrInputIsAnError) {
  const fs::path dir = FreshDir("bad_arguments");
  EXPECT_NE(Batch(dir, {"--shard", "4/4"}), 0);
  EXPECT_NE(Batch(dir, {"--frames", "7-9"}), 0);
  EXPECT_NE(Batch(dir, {"--threads", "-1"}), 0);
  EXPECT_EQ(DoneMarkers(dir), 0U);
}

}  // namespace
}  // namespace lidarclust
