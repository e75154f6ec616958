// Running a shell command from a test: its exit status and its output (stdout and stderr
// together), for tests that drive other tools (node, npm).
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace tether_test {

struct Shell {
  int status;
  std::string out;
};

inline Shell sh(const std::string& cmd) {
  Shell r{-1, ""};
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen((cmd + " 2>&1").c_str(), "r"), ::pclose);
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p.get())) > 0) r.out.append(buf.data(), n);
  r.status = ::pclose(p.release());
  return r;
}

}  // namespace tether_test
