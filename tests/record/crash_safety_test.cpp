// Crash safety: a recording process killed with SIGKILL leaves readable every message it handed
// to the OS -- each one with flush: true, those of every finished chunk otherwise (the open
// chunk is lost); one interrupted with SIGINT closes its log completely.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fcntl.h>
#include <thread>

#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "test_files.hpp"

using namespace tether::record;

namespace {

const std::string kChild = std::string(TETHER_BINARY_DIR) + "/tests/record_crash_child";

// `out_fd`: where the child's stdout goes (-1: this process's).
pid_t spawn(const std::string& mode, const std::string& path, const std::string& extra = "",
            int out_fd = -1) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (out_fd >= 0) ::dup2(out_fd, 1);
    if (extra.empty())
      ::execl(kChild.c_str(), kChild.c_str(), mode.c_str(), path.c_str(), static_cast<char*>(nullptr));
    else
      ::execl(kChild.c_str(), kChild.c_str(), mode.c_str(), path.c_str(), extra.c_str(),
              static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Messages readable in the log once at least `n` are there (0 after a timeout).
size_t wait_for_messages(const std::string& path, size_t n, pid_t child) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) {
      ADD_FAILURE() << "child ended early with status " << status;
      return 0;
    }
    try {
      McapReader r(path);
      if (r.messages().size() >= n) return r.messages().size();
    } catch (const McapError&) {  // not created yet
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

// Every message of the log decodes as a Target with ids 0, 1, 2... (nothing lost, nothing torn).
void expect_intact_targets(const McapReader& r) {
  for (size_t i = 0; i < r.messages().size(); ++i) {
    const tether::Packet p = decode_packet("Target", r.read_data(r.messages()[i]), 0);
    ASSERT_EQ(p.as<tether::Target>()->id, static_cast<int>(i));
  }
}

}  // namespace

TEST(CrashSafety, WriterKilledWithSigkillKeepsEveryMessageWrittenBefore) {
  const std::string path = rtest::temp_path("killed_writer.mcap");
  const pid_t pid = spawn("writer", path);
  ASSERT_GT(pid, 0);
  const size_t seen = wait_for_messages(path, 50, pid);
  ::kill(pid, SIGKILL);
  const int status = wait_exit(pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  ASSERT_GE(seen, 50u);
  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_GE(r.messages().size(), seen);
  EXPECT_NE(r.status().describe(r.messages().size()).find("truncated log: read "), std::string::npos);
  expect_intact_targets(r);
}

TEST(CrashSafety, GraphKilledWithSigkillKeepsEveryMessageRecordedBefore) {
  const std::string path = rtest::temp_path("killed_graph.mcap");
  const pid_t pid = spawn("graph", path);
  ASSERT_GT(pid, 0);
  const size_t seen = wait_for_messages(path, 50, pid);
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_GE(seen, 50u);
  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_GE(r.messages().size(), seen);
  expect_intact_targets(r);
}

TEST(CrashSafety, GraphInterruptedWithSigintClosesItsLog) {
  const std::string path = rtest::temp_path("interrupted_graph.mcap");
  const pid_t pid = spawn("graph", path);
  ASSERT_GT(pid, 0);
  const size_t seen = wait_for_messages(path, 50, pid);
  ::kill(pid, SIGINT);
  const int status = wait_exit(pid);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);  // interrupted, not failed
  McapReader r(path);
  EXPECT_TRUE(r.status().complete) << r.status().problem;
  EXPECT_GE(r.messages().size(), seen);
  expect_intact_targets(r);
}

// Chunked (the recorder's default): the child reports each time a chunk reached the OS; after
// the kill every message of those chunks reads back, in order, and the log is cut short, not
// damaged. In each compression.
class CrashChunked : public ::testing::TestWithParam<std::string> {};

TEST_P(CrashChunked, WriterKilledWithSigkillKeepsEveryFinishedChunk) {
  const std::string path = rtest::temp_path("killed_chunked_" + GetParam() + ".mcap");
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = spawn("chunked", path, GetParam(), fds[1]);
  ASSERT_GT(pid, 0);
  ::close(fds[1]);
  FILE* out = ::fdopen(fds[0], "r");
  ASSERT_NE(out, nullptr);
  // Wait for three chunks, then kill at once.
  unsigned long long on_disk = 0, reports = 0;
  while (reports < 3 && std::fscanf(out, "on_disk %llu\n", &on_disk) == 1) ++reports;
  ::kill(pid, SIGKILL);
  const int status = wait_exit(pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  // What the child reported before it died (a report may still be in the pipe).
  while (std::fscanf(out, "on_disk %llu\n", &on_disk) == 1) ++reports;
  std::fclose(out);
  ASSERT_GE(reports, 3u);
  ASSERT_GT(on_disk, 0u);

  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_FALSE(r.status().damaged) << r.status().problem;
  EXPECT_GE(r.messages().size(), on_disk) << r.status().describe(r.messages().size());
  EXPECT_EQ(r.status().intact_messages, r.messages().size());  // every chunk's CRC matched
  const std::string want = GetParam() == "none" ? "none" : GetParam();
  EXPECT_GE(r.chunk_compressions().count(want) ? r.chunk_compressions().at(want) : 0, reports);
  expect_intact_targets(r);
}

INSTANTIATE_TEST_SUITE_P(Compressions, CrashChunked, ::testing::Values("none", "lz4", "zstd"));

TEST(CrashSafety, GraphWithFlushKilledWithSigkillKeepsEveryMessageRecordedBefore) {
  const std::string path = rtest::temp_path("killed_graph_flush.mcap");
  const pid_t pid = spawn("graph", path, "flush");
  ASSERT_GT(pid, 0);
  const size_t seen = wait_for_messages(path, 20, pid);
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_GE(seen, 20u);
  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_TRUE(r.chunk_compressions().empty());  // unchunked, as before chunks
  EXPECT_GE(r.messages().size(), seen);
  expect_intact_targets(r);
}

// A stream that stops (or a source that hangs) leaves its last messages in the open chunk; in a
// real-time run the recorder finishes a chunk that has waited chunk_seconds (1 s), so they reach
// the file without another message coming, and a kill then loses none of them.
TEST(CrashSafety, AStreamThatStopsHasItsLastChunkWrittenWithinChunkSeconds) {
  const std::string path = rtest::temp_path("idle_graph.mcap");
  const pid_t pid = spawn("idle", path);
  ASSERT_GT(pid, 0);
  const size_t seen = wait_for_messages(path, 20, pid);
  ::kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_EQ(seen, 20u);
  McapReader r(path);
  EXPECT_FALSE(r.status().complete);
  EXPECT_FALSE(r.status().damaged) << r.status().problem;
  EXPECT_EQ(r.messages().size(), 20u);
  EXPECT_FALSE(r.chunk_compressions().empty());
  expect_intact_targets(r);
}
