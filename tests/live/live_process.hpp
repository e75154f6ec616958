// A `tether run GRAPH --live 0 ...` process for the live view's tests: started in the
// background, its URL read from its log, stopped with SIGINT (SIGKILL if it does not end), and
// the npm clients the tests drive it with (tests/live/package.json, installed by `npm ci` into
// the build folder on first use).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "scratch.hpp"
#include "shell.hpp"

namespace live_test {

inline const std::string kNpmDir = std::string(TETHER_BINARY_DIR) + "/live-npm";
inline const std::string kTestDir = std::string(TETHER_SOURCE_DIR) + "/tests/live";

/// "" when node and the npm packages are ready; else why not. `need_browser` also asks for
/// Debian's chromium. Only a missing node or chromium is a reason to skip (the caller decides).
inline std::string missing_tool(bool need_browser) {
  if (tether_test::sh("node --version").status != 0) return "node is not installed";
  if (need_browser && tether_test::sh("command -v chromium").status != 0)
    return "chromium is not installed (apt-get install chromium)";
  return "";
}

/// Installs tests/live/package-lock.json's packages into <build>/live-npm; "" or npm's output.
inline std::string npm_ready() {
  namespace fs = std::filesystem;
  const std::string stamp = kNpmDir + "/node_modules/.tether-lock-copy";
  const std::string lock = kTestDir + "/package-lock.json";
  fs::create_directories(kNpmDir);
  // flock: test cases run in parallel and must not install twice at once. Reinstalled when
  // the lockfile changes.
  const auto s = tether_test::sh(
      "cd '" + kNpmDir + "' && flock install.lock sh -c 'cmp -s \"" + lock + "\" \"" + stamp +
      "\" || { cp \"" + kTestDir + "/package.json\" \"" + lock + "\" . && timeout 300 npm ci "
      "--no-audit --no-fund --loglevel=error && cp \"" + lock + "\" \"" + stamp + "\"; }'");
  if (s.status != 0) return "npm ci in " + kNpmDir + " failed: " + s.out;
  return "";
}

/// node SCRIPT ARGS with the test packages on NODE_PATH; the script's output.
inline tether_test::Shell node(const std::string& script, const std::string& args) {
  return tether_test::sh("cd '" + kTestDir + "' && NODE_PATH='" + kNpmDir +
                         "/node_modules' timeout 240 node " + script + " " + args);
}

class TetherProcess {
 public:
  /// Starts `tether run ARGS` (ARGS split at spaces) and waits for the live view's URL.
  explicit TetherProcess(const std::string& args) {
    log_ = tether_test::scratch_path("tether_live_" + std::to_string(count()++) + ".log");
    std::vector<std::string> argv_s = {std::string(TETHER_BINARY_DIR) + "/bin/tether", "run"};
    size_t start = 0;
    while (start < args.size()) {
      size_t end = args.find(' ', start);
      if (end == std::string::npos) end = args.size();
      if (end > start) argv_s.push_back(args.substr(start, end - start));
      start = end + 1;
    }
    pid_ = ::fork();
    if (pid_ == 0) {
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::chdir(TETHER_SOURCE_DIR);
      std::vector<char*> argv;
      for (auto& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    const std::regex re("(?:live view|foxglove_server): (http://[0-9.]+:([0-9]+)/[^ ]*)");
    for (int i = 0; i < 300 && url_.empty(); ++i) {  // plugins load in about a second
      std::smatch m;
      const std::string text = tether_test::slurp(log_);
      if (std::regex_search(text, m, re)) {
        url_ = m[1];
        port_ = std::stoi(m[2]);
      } else if (exited()) {
        break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
  }
  ~TetherProcess() { stop(); }

  const std::string& url() const { return url_; }  ///< http://127.0.0.1:PORT/[?token=...]
  std::string ws_url() const { return url_.empty() ? "" : "ws" + url_.substr(4); }
  int port() const { return port_; }
  std::string log() const { return tether_test::slurp(log_); }
  pid_t pid() const { return pid_; }

  bool exited() {
    if (done_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      done_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return done_;
  }

  /// SIGINT, then up to 10 s for the run to end (SIGKILL after); the exit code.
  int stop() {
    if (pid_ <= 0) return -1;
    if (!exited()) ::kill(pid_, SIGINT);
    for (int i = 0; i < 200 && !exited(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!exited()) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
      done_ = true;
      code_ = -9;
    }
    return code_;
  }

 private:
  static int& count() {
    static int n = 0;
    return n;
  }
  std::string log_, url_;
  int port_ = 0;
  pid_t pid_ = -1;
  bool done_ = false;
  int code_ = -1;
};

}  // namespace live_test
