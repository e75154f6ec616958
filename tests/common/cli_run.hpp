// Running build/bin/tether as users do, from a test: exit code, stdout and stderr apart (the
// JSON contract is stdout's last line; progress and errors go to stderr).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "scratch.hpp"

namespace tether_test {

struct CliRun {
  int code = -1;  ///< exit code; -1 when killed by a signal
  std::string out, err;

  /// stdout's last non-empty line as JSON, keys in their written order.
  nlohmann::ordered_json last() const {
    std::istringstream in(out);
    std::string line, last;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    return nlohmann::ordered_json::parse(last);
  }
};

/// `tether ARGS` (ARGS as a shell would split them) from the build tree.
inline CliRun run_tether(const std::string& args) {
  const std::string o = scratch_path("cli_stdout"), e = scratch_path("cli_stderr");
  const std::string cmd =
      std::string(TETHER_BINARY_DIR) + "/bin/tether " + args + " >" + o + " 2>" + e;
  CliRun r;
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(o);
  r.err = slurp(e);
  return r;
}

}  // namespace tether_test
