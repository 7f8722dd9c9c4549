#pragma once
// A headless Chromium driven through the DevTools protocol over --remote-debugging-pipe (fd 3:
// commands in, fd 4: responses and events out, NUL-separated JSON), for the viewer's browser
// test. POSIX only; no websocket, no npm package needed.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace lidarclust::testing {

/// The Chromium to test with: $LIDARCLUST_CHROMIUM, else /usr/bin/chromium.
inline std::filesystem::path ChromiumPath() {
  const char* env = std::getenv("LIDARCLUST_CHROMIUM");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path("/usr/bin/chromium");
}

class ChromiumPipe {
 public:
  /// Starts Chromium headless with a fresh profile in `profile_dir` and the flags WebGL needs
  /// on machines without a GPU (SwiftShader through ANGLE; not --disable-gpu, which leaves a
  /// WebGL canvas blank).
  ChromiumPipe(const std::filesystem::path& exe, const std::filesystem::path& profile_dir,
               const std::filesystem::path& log_file) {
    int to_chrome[2], from_chrome[2];
    if (pipe(to_chrome) != 0 || pipe(from_chrome) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      // Child: fd 3 = commands from us, fd 4 = answers to us; stdout/stderr to the log.
      const int log = open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (log >= 0) {
        dup2(log, 1);
        dup2(log, 2);
      }
      const int in = dup(to_chrome[0]);
      const int out = dup(from_chrome[1]);
      dup2(in, 3);
      dup2(out, 4);
      for (int fd = 5; fd < 1024; ++fd) close(fd);
      const std::string profile = "--user-data-dir=" + profile_dir.string();
      std::vector<std::string> args = {exe.string(),
                                       "--headless",
                                       "--no-sandbox",
                                       "--use-angle=swiftshader",
                                       "--enable-unsafe-swiftshader",
                                       "--disable-background-networking",
                                       "--disable-component-update",
                                       "--disable-sync",
                                       "--no-first-run",
                                       "--no-default-browser-check",
                                       "--remote-debugging-pipe",
                                       "--window-size=1400,800",
                                       profile,
                                       "about:blank"};
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(to_chrome[0]);
    close(from_chrome[1]);
    write_fd_ = to_chrome[1];
    read_fd_ = from_chrome[0];
    signal(SIGPIPE, SIG_IGN);
  }

  ChromiumPipe(const ChromiumPipe&) = delete;
  ChromiumPipe& operator=(const ChromiumPipe&) = delete;

  ~ChromiumPipe() {
    try {
      Send("Browser.close", nlohmann::json::object(), "");
    } catch (...) {
    }
    close(write_fd_);
    close(read_fd_);
    for (int i = 0; i < 100; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }

  /// Sends a command and waits for its answer (events that arrive meanwhile are kept); throws
  /// std::runtime_error on a protocol error or after `timeout`.
  nlohmann::json Call(const std::string& method, const nlohmann::json& params,
                      const std::string& session,
                      std::chrono::seconds timeout = std::chrono::seconds(60)) {
    const int id = Send(method, params, session);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      nlohmann::json message = Next(deadline, method);
      if (message.contains("id") && message["id"] == id) {
        if (message.contains("error")) {
          throw std::runtime_error(method + ": " + message["error"].dump());
        }
        return message["result"];
      }
      events.push_back(std::move(message));
    }
  }

  /// Waits until an event named `method` has arrived at or after events[from] (all are kept in
  /// `events`).
  void WaitForEvent(const std::string& method, std::size_t from, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (std::size_t seen = from;; ++seen) {
      while (seen >= events.size()) events.push_back(Next(deadline, method));
      if (events[seen].value("method", "") == method) return;
    }
  }

  /// Every event received so far.
  std::vector<nlohmann::json> events;

 private:
  int Send(const std::string& method, const nlohmann::json& params, const std::string& session) {
    nlohmann::json message = {{"id", ++last_id_}, {"method", method}, {"params", params}};
    if (!session.empty()) message["sessionId"] = session;
    std::string text = message.dump();
    text.push_back('\0');
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = write(write_fd_, text.data() + done, text.size() - done);
      if (n <= 0) throw std::runtime_error("chromium pipe closed while sending " + method);
      done += static_cast<std::size_t>(n);
    }
    return last_id_;
  }

  nlohmann::json Next(std::chrono::steady_clock::time_point deadline, const std::string& what) {
    while (true) {
      const auto nul = buffer_.find('\0');
      if (nul != std::string::npos) {
        nlohmann::json message = nlohmann::json::parse(buffer_.substr(0, nul));
        buffer_.erase(0, nul + 1);
        return message;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) throw std::runtime_error("timed out waiting for " + what);
      pollfd fd{read_fd_, POLLIN, 0};
      if (poll(&fd, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[65536];
      const ssize_t n = read(read_fd_, chunk, sizeof chunk);
      if (n <= 0) throw std::runtime_error("chromium exited while waiting for " + what);
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  pid_t pid_ = -1;
  int write_fd_ = -1;
  int read_fd_ = -1;
  int last_id_ = 0;
  std::string buffer_;
};

}  // namespace lidarclust::testing
