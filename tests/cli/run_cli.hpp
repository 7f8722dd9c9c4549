#pragma once
// Runs the lidarclust executable with arguments and collects its exit code and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "test_paths.hpp"

namespace lidarclust::testing {

/// Exit code and output of one CLI run.
struct CliOutput {
  /// The process's exit code (-1 when it did not exit normally).
  int exit_code = -1;
  /// stdout and stderr, interleaved.
  std::string text;
};

/// `lidarclust <args>` through the shell, stderr folded into stdout.
inline CliOutput RunLidarclust(const std::string& args) {
  const std::string command = CliPath().string() + " " + args + " 2>&1";
  CliOutput r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.text += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace lidarclust::testing
