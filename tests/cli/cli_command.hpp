#pragma once
// Runs the built lidarclust with arguments, for the CLI tests: exit code, output, peak memory.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "test_paths.hpp"

namespace lidarclust::testing {

/// What a command did.
struct CliResult {
  /// Exit code; -1 when the process was killed by a signal.
  int exit_code = -1;
  /// Standard output and standard error together.
  std::string out;
  /// Peak resident set size of the process, bytes (getrusage of the child).
  long long peak_rss_bytes = 0;
};

/// Runs `lidarclust ARGS...` (no shell) and waits for it.
inline CliResult Cli(const std::vector<std::string>& args) {
  CliResult result;
  char log[] = "/tmp/lidarclust_cli_XXXXXX";
  const int fd = mkstemp(log);
  std::vector<std::string> argv = {CliPath().string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> c_argv;
    for (auto& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execv(c_argv[0], c_argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.peak_rss_bytes = static_cast<long long>(usage.ru_maxrss) * 1024;
  if (FILE* f = std::fopen(log, "r")) {
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) result.out.append(buffer, n);
    std::fclose(f);
  }
  close(fd);
  std::remove(log);
  return result;
}

/// The number of lines of a text.
inline std::size_t Lines(const std::string& text) {
  std::size_t lines = 0;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

}  // namespace lidarclust::testing
