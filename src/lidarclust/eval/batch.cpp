#include "lidarclust/eval/batch.hpp"

#include <fmt/core.h>
#include <signal.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>

#include "lidarclust/core/parallel.hpp"
#include "lidarclust/io/atomic_file.hpp"

namespace lidarclust::eval {
namespace fs = std::filesystem;
namespace {

/// OUT/<id> + suffix, e.g. OUT/00/000000.pred.
fs::path OutputPath(const fs::path& out_dir, const FrameRef& frame, std::string_view suffix) {
  return out_dir / (frame.id + std::string(suffix));
}

void WritePredFile(const fs::path& path, const Labels& labels) {
  std::string bytes(labels.size() * 4, '\0');
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto u = static_cast<std::uint32_t>(labels[i]);  // little-endian, METRICS.md
    for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<char>((u >> (8 * b)) & 0xFFU);
  }
  io::WriteTextAtomically(path, bytes);
}

std::string TimingJson(const FrameRef& frame, const FrameTiming& timing) {
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  nlohmann::ordered_json points = nlohmann::ordered_json::object();
  for (const StageSample& s : timing) {
    stages[s.name] = s.ms;
    if (s.points_after >= 0) points[s.name] = s.points_after;
  }
  return nlohmann::ordered_json{{"frame", frame.id}, {"stages_ms", stages}, {"points", points}}
             .dump(1) +
         "\n";
}

/// Writes every output of one frame, the done marker last.
void WriteFrame(const fs::path& out_dir, const FrameRef& frame, const FrameOutputs& out) {
  nlohmann::ordered_json files = nlohmann::ordered_json::array();
  WritePredFile(OutputPath(out_dir, frame, ".pred"), out.file_labels);
  files.push_back(frame.id + ".pred");
  for (const auto& [suffix, contents] : out.files) {
    io::WriteTextAtomically(OutputPath(out_dir, frame, "." + suffix), contents);
    files.push_back(frame.id + "." + suffix);
  }
  io::WriteTextAtomically(OutputPath(out_dir, frame, ".timing.json"),
                          TimingJson(frame, out.timing));
  files.push_back(frame.id + ".timing.json");
  io::WriteTextAtomically(
      DoneMarker(out_dir, frame),
      nlohmann::ordered_json{{"frame", frame.id}, {"files", files}}.dump() + "\n");
}

/// True when `pid` (the digits after ".tmp-") names a running process of this machine: a batch
/// writing the same frame right now, whose file must not be pulled away from under it.
bool WriterIsAlive(const std::string& pid_text) {
  int pid = 0;
  const auto [ptr, ec] = std::from_chars(pid_text.data(), pid_text.data() + pid_text.size(), pid);
  if (ec != std::errc() || ptr != pid_text.data() + pid_text.size() || pid <= 0) return false;
  return ::kill(pid, 0) == 0 || errno == EPERM;
}

/// Removes temporary files (`<name>.tmp-<pid>`, the pid no longer running) a killed run left for
/// the frames about to be redone. Frames of other shards are never touched, so shards may share one
/// folder.
void RemoveStaleTemporaries(const fs::path& out_dir, const std::vector<const FrameRef*>& todo) {
  std::set<fs::path> prefixes;
  for (const FrameRef* f : todo) prefixes.insert(out_dir / (f->id + "."));
  std::error_code ec;
  for (fs::recursive_directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::size_t tmp = name.find(".tmp-");
    if (tmp == std::string::npos || WriterIsAlive(name.substr(tmp + 5))) continue;
    const std::string full = it->path().string();
    for (std::size_t dot = full.find('.', full.size() - name.size()); dot != std::string::npos;
         dot = full.find('.', dot + 1)) {
      if (prefixes.contains(fs::path(full.substr(0, dot + 1)))) {
        std::error_code ignored;
        fs::remove(it->path(), ignored);
        break;
      }
    }
  }
}

}  // namespace

void Shard::Validate() const {
  if (count < 1) throw std::invalid_argument("--shard: the shard count must be at least 1");
  if (index >= count) {
    throw std::invalid_argument(
        fmt::format("--shard: index {} is not below the shard count {}", index, count));
  }
}

Shard ParseShard(std::string_view text) {
  const std::size_t slash = text.find('/');
  const auto parse = [&](std::string_view digits) {
    std::size_t v = 0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size()) {
      throw std::invalid_argument("--shard: '" + std::string(text) +
                                  "' is not I/N (e.g. 0/4: the first of four shards)");
    }
    return v;
  };
  if (slash == std::string_view::npos) parse("");
  Shard s{parse(text.substr(0, slash)), parse(text.substr(slash + 1))};
  s.Validate();
  return s;
}

std::vector<FrameRef> ShardFrames(const std::vector<FrameRef>& frames, const Shard& shard) {
  shard.Validate();
  std::vector<FrameRef> out;
  for (std::size_t i = shard.index; i < frames.size(); i += shard.count) out.push_back(frames[i]);
  return out;
}

void BatchSettings::Validate() const {
  if (out_dir.empty()) throw std::invalid_argument("out_dir: no output folder given");
  if (threads < 0) throw std::invalid_argument("threads: must be 0 (all cores) or more");
}

fs::path DoneMarker(const fs::path& out_dir, const FrameRef& frame) {
  return OutputPath(out_dir, frame, ".done");
}

BatchReport RunBatch(const std::vector<FrameRef>& frames, const FrameProcessor& process,
                     const BatchSettings& settings,
                     const std::function<void(const BatchProgress&)>& on_progress) {
  settings.Validate();
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(settings.out_dir);
  std::vector<const FrameRef*> todo;
  std::vector<bool> skipped(frames.size(), false);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    std::error_code ec;
    skipped[i] = fs::exists(DoneMarker(settings.out_dir, frames[i]), ec);
    if (skipped[i]) continue;
    todo.push_back(&frames[i]);
    fs::create_directories(OutputPath(settings.out_dir, frames[i], "").parent_path());
  }
  RemoveStaleTemporaries(settings.out_dir, todo);

  // Per frame: its timing when written, its error when it failed.
  std::vector<FrameTiming> timings(frames.size());
  std::vector<std::string> errors(frames.size());
  std::vector<bool> written(frames.size(), false);
  std::mutex mutex;
  BatchProgress progress;
  progress.total = frames.size();
  progress.skipped = frames.size() - todo.size();
  const auto report_progress = [&] {
    progress.elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (on_progress) on_progress(progress);
  };
  {
    const std::lock_guard lock(mutex);
    report_progress();
  }
  const auto run_one = [&](std::size_t k) {
    const std::size_t i = static_cast<std::size_t>(todo[k] - frames.data());
    std::string error;
    bool ok = false;
    try {
      const FrameOutputs out = process(LoadFrame(frames[i]));
      WriteFrame(settings.out_dir, frames[i], out);
      timings[i] = out.timing;
      ok = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
    const std::lock_guard lock(mutex);
    // Under the lock: a std::vector<bool> packs many frames into one word, so unlocked writes
    // of two frames would race (ThreadSanitizer found it) and could lose a written frame.
    written[i] = ok;
    errors[i] = std::move(error);
    ++progress.finished;
    if (!written[i]) ++progress.failed;
    report_progress();
  };
  if (settings.threads == 1) {
    for (std::size_t k = 0; k < todo.size(); ++k) run_one(k);
  } else {
    parallel::WithThreads(settings.threads, [&] {
      parallel::ParallelFor(0, todo.size(), 1, [&](std::size_t lo, std::size_t hi) {
        for (std::size_t k = lo; k != hi; ++k) run_one(k);
      });
    });
  }

  BatchReport report;
  std::vector<FrameTiming> written_timings;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (skipped[i]) {
      report.skipped.push_back(frames[i].id);
    } else if (written[i]) {
      report.written.push_back(frames[i].id);
      written_timings.push_back(timings[i]);
    } else {
      report.failed.emplace_back(frames[i].id, errors[i]);
    }
  }
  report.runtime = SummariseRuntime(written_timings);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string FormatProgress(const BatchProgress& p, int width) {
  const std::size_t done = p.finished + p.skipped;
  const double share =
      p.total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(p.total);
  const int filled = static_cast<int>(std::floor(share * width));
  std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                    std::string(static_cast<std::size_t>(std::max(0, width - filled)), '.') + "]";
  // Frames per second over the frames processed in this run (skipped ones cost nothing).
  const double fps = p.elapsed_s > 0.0 ? static_cast<double>(p.finished) / p.elapsed_s : 0.0;
  std::string eta = "--:--";
  if (fps > 0.0) {
    const auto left_s =
        static_cast<long long>(std::ceil(static_cast<double>(p.total - done) / fps));
    eta = fmt::format("{}:{:02}", left_s / 60, left_s % 60);
  }
  std::string line =
      fmt::format("{} {}/{} frames  {:.1f} fps  ETA {}", bar, done, p.total, fps, eta);
  if (p.failed > 0) line += fmt::format("  ({} failed)", p.failed);
  return line;
}

}  // namespace lidarclust::eval
