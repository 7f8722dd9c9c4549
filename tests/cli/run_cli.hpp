#pragma once
// Runs the lidarclust executable through the shell with an argument string and collects its
// exit code and output (cli_command.hpp runs it without a shell and also reports peak memory).
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "lidarclust/io/atomic_file.hpp"
#include "test_paths.hpp"

namespace lidarclust::testing {

/// Exit code and output of one CLI run.
struct CliOutput {
  /// The process's exit code (-1 when it did not exit normally).
  int exit_code = -1;
  /// stdout, with stderr interleaved unless they were asked for apart.
  std::string out;
  /// stderr, when asked for apart (RunLidarclustSplit), else empty.
  std::string err;
};

namespace detail {
inline CliOutput RunShell(const std::string& command) {
  CliOutput r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.out.append(buffer.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
}  // namespace detail

/// `lidarclust <args>` through the shell, stderr folded into stdout.
inline CliOutput RunLidarclust(const std::string& args) {
  return detail::RunShell(CliPath().string() + " " + args + " 2>&1");
}

/// `lidarclust <args>` through the shell, stdout and stderr apart.
inline CliOutput RunLidarclustSplit(const std::string& args) {
  // One file per call and process: ctest runs the tests of a file in parallel processes.
  static int calls = 0;
  const std::filesystem::path err_file = std::filesystem::temp_directory_path() /
                                         ("lidarclust_cli_stderr_" + std::to_string(::getpid()) +
                                          "_" + std::to_string(++calls) + ".txt");
  CliOutput r = detail::RunShell(CliPath().string() + " " + args + " 2>" + err_file.string());
  r.err = io::ReadWholeFile(err_file);
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace lidarclust::testing
