// Fault injection on a recording process (tests/faults/fault_child.cpp): SIGKILL, a disk that
// fills up, a source that hangs. Whatever a sink wrote before the fault stays readable: every
// MCAP message, every CSV row, complete and in order.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace tether::record;

namespace {

const std::string kChild = std::string(TETHER_BINARY_DIR) + "/tests/fault_child";

struct Child {
  pid_t pid = -1;
  std::string dir, err_path;
  std::string data;  ///< where its files are read back: `dir`, or a copy of it
};

// Starts the child in a fresh folder; `env` entries are NAME=VALUE; `wrap` runs the child
// under another command (e.g. unshare), its arguments before the child's.
Child spawn(const std::string& mode, const std::string& name,
            const std::vector<std::string>& env = {}, const std::vector<std::string>& wrap = {}) {
  Child c;
  c.dir = tether_test::scratch_path(name);
  fs::create_directories(c.dir);
  c.err_path = c.dir + "/stderr.txt";
  c.data = c.dir;
  c.pid = ::fork();
  if (c.pid == 0) {
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
    std::FILE* err = std::freopen(c.err_path.c_str(), "w", stderr);
    (void)err;
    std::vector<const char*> argv;
    for (const std::string& w : wrap) argv.push_back(w.c_str());
    argv.push_back(kChild.c_str());
    argv.push_back(mode.c_str());
    argv.push_back(c.dir.c_str());
    argv.push_back(nullptr);
    ::execvp(argv[0], const_cast<char* const*>(argv.data()));
    ::_exit(127);
  }
  return c;
}

size_t messages_in(const std::string& path) {
  try {
    return McapReader(path).messages().size();
  } catch (const McapError&) {  // not created yet
    return 0;
  }
}

// Waits until the log holds `n` messages; false on a timeout or when the child ended first.
bool wait_for_messages(const Child& c, size_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) {
      ADD_FAILURE() << "child ended early with status " << status << ": "
                    << tether_test::slurp(c.err_path);
      return false;
    }
    if (messages_in(c.dir + "/run.mcap") >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "no " << n << " messages in 30 s: " << tether_test::slurp(c.err_path);
  return false;
}

// Waits for the child to end (at most `seconds`; then it is killed and the test fails).
int wait_exit(const Child& c, int seconds = 30) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  int status = 0;
  while (::waitpid(c.pid, &status, WNOHANG) != c.pid) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      ADD_FAILURE() << "child did not end within " << seconds << " s";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status;
}

// Every message of the log is a Target with ids 0, 1, 2...; returns how many.
size_t intact_targets(const std::string& path) {
  McapReader r(path);
  for (size_t i = 0; i < r.messages().size(); ++i) {
    const tether::Packet p = decode_packet("Target", r.read_data(r.messages()[i]), 0);
    EXPECT_EQ(p.as<tether::Target>()->id, static_cast<int>(i));
  }
  return r.messages().size();
}

// The rows of a CSV sink after its header: each complete (ends in a newline) and numbered in
// order by `column` (frame - 1 for targets, the velocity for commands); returns how many.
size_t complete_rows(const std::string& path, const std::string& header_start, int column,
                     int first) {
  const std::string text = tether_test::slurp(path);
  if (text.empty()) return 0;
  EXPECT_EQ(text.back(), '\n') << path << ": a torn last row";
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind(header_start, 0), 0u) << path << ": " << line;
  size_t rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string cell; std::getline(cs, cell, ',');) cells.push_back(cell);
    EXPECT_GT(cells.size(), static_cast<size_t>(column)) << path << ": " << line;
    if (cells.size() <= static_cast<size_t>(column)) break;
    EXPECT_EQ(std::stod(cells[column]), static_cast<double>(first + static_cast<int>(rows)))
        << path << " row " << rows + 1 << ": " << line;
    ++rows;
  }
  return rows;
}

size_t target_rows(const Child& c) { return complete_rows(c.data + "/targets.csv", "frame,", 0, 1); }
size_t command_rows(const Child& c) {
  return complete_rows(c.data + "/commands.csv", "stamp_ns,", 2, 0);
}

}  // namespace

// Issue 8, defect 8: after a SIGKILL at 4 s, target_csv_writer and command_log had 0 of 38
// rows on disk (held in their streams' buffers) while the MCAP of the same run had all.
TEST(SinkFaults, SigkillLosesNoCsvOrCommandRow) {
  Child c = spawn("sinks", "kill");
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(wait_for_messages(c, 30));
  // A message every 10 ms: the sinks are each at most the message in flight behind.
  ::kill(c.pid, SIGKILL);
  const int status = wait_exit(c);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  const size_t logged = intact_targets(c.dir + "/run.mcap");
  ASSERT_GE(logged, 30u);
  EXPECT_GE(target_rows(c) + 2, logged);
  EXPECT_GE(command_rows(c) + 2, logged);
}

// With `buffered: true` rows are written in blocks, and a clean stop still writes them all.
TEST(SinkFaults, BufferedSinksWriteEveryRowOnACleanStop) {
  Child c = spawn("sinks", "buffered", {"BUFFERED=1"});
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(wait_for_messages(c, 30));
  ::kill(c.pid, SIGINT);
  const int status = wait_exit(c);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130) << tether_test::slurp(c.err_path);
  McapReader r(c.dir + "/run.mcap");
  EXPECT_TRUE(r.status().complete) << r.status().problem;
  const size_t logged = intact_targets(c.dir + "/run.mcap");
  EXPECT_EQ(target_rows(c), logged);
  EXPECT_EQ(command_rows(c), logged);
}

// A write that fails (past RLIMIT_FSIZE: EFBIG; a full disk: ENOSPC) ends the run with an
// error naming the file; what was written before stays readable.
void expect_clean_write_failure(const Child& c, const std::string& errno_text) {
  const int status = wait_exit(c);
  const std::string err = tether_test::slurp(c.err_path);
  ASSERT_TRUE(WIFEXITED(status)) << status << ": " << err;
  if (WEXITSTATUS(status) == 32) GTEST_SKIP() << "tmpfs mount refused: " << err;
  EXPECT_EQ(WEXITSTATUS(status), 1) << err;
  EXPECT_NE(err.find("run failed: node '"), std::string::npos) << err;
  EXPECT_NE(err.find(errno_text), std::string::npos) << err;
  // Whichever file filled first is named with its path.
  EXPECT_NE(err.find(c.dir + "/"), std::string::npos) << err;
  const size_t logged = intact_targets(c.data + "/run.mcap");
  EXPECT_GT(logged, 10u);
  McapReader r(c.data + "/run.mcap");
  EXPECT_FALSE(r.status().damaged) << r.status().problem;
  EXPECT_GT(target_rows(c), 10u);
  EXPECT_GT(command_rows(c), 10u);
}

TEST(SinkFaults, AFileSizeLimitEndsTheRunWithAClearErrorAndKeepsWhatWasWritten) {
  Child c = spawn("sinks", "fsize", {"FSIZE=8192"});
  ASSERT_GT(c.pid, 0);
  expect_clean_write_failure(c, "File too large");
}

// A real full disk: a 64 KiB tmpfs over the child's folder in a private mount namespace (needs
// root or user namespaces; skipped, saying so, where neither is allowed). The files are copied
// out of the namespace when the child ends.
TEST(SinkFaults, AFullDiskEndsTheRunWithAClearErrorAndKeepsWhatWasWritten) {
  const bool root = ::geteuid() == 0;
  if (std::system(root ? "unshare --mount true >/dev/null 2>&1"
                       : "unshare --mount --map-root-user true >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "cannot make a mount namespace here (unshare --mount refused)";
  const std::string dir = tether_test::scratch_path("full"), out = dir + "_files";
  fs::create_directories(out);
  std::vector<std::string> wrap = {"unshare", "--mount"};
  if (!root) wrap.push_back("--map-root-user");
  wrap.insert(wrap.end(), {"sh", "-c",
                           "mount -t tmpfs -o size=64k tmpfs '" + dir + "' || exit 32; \"$0\" "
                           "\"$@\"; rc=$?; cp '" + dir + "'/* '" + out + "'/; exit $rc"});
  Child c = spawn("sinks", "full", {}, wrap);
  ASSERT_GT(c.pid, 0);
  c.data = out;
  expect_clean_write_failure(c, "No space left on device");
}

// A source stuck inside process() (a driver blocked in a read, deaf to stop requests): the
// watchdog names it, recording goes on up to it, and a third Ctrl-C ends the process.
TEST(SinkFaults, AHangingSourceIsNamedByTheWatchdogAndThreeSigintsEndTheProcess) {
  // The third SIGINT leaves on purpose with threads running; under ThreadSanitizer that is
  // not a leak to report.
  const char* tsan = std::getenv("TSAN_OPTIONS");
  Child c = spawn("hang", "hang",
                  {"TSAN_OPTIONS=" + std::string(tsan ? tsan : "") + " report_thread_leaks=0"});
  ASSERT_GT(c.pid, 0);
  ASSERT_TRUE(wait_for_messages(c, 20));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::string err;
  while (std::chrono::steady_clock::now() < deadline &&
         (err = tether_test::slurp(c.err_path)).find("watchdog: node 'src'") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_NE(err.find("watchdog: node 'src' (plugin 'f_paced_targets') has not returned from "
                     "process() for"),
            std::string::npos)
      << err;
  for (int i = 0; i < 3; ++i) {
    ::kill(c.pid, SIGINT);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const int status = wait_exit(c, 10);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(intact_targets(c.dir + "/run.mcap"), 20u);
  EXPECT_EQ(target_rows(c), 20u);
  EXPECT_EQ(command_rows(c), 20u);
}
