// Chrome trace-event JSON (chrome://tracing, Perfetto): one complete event per process() call.
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "schedulers.hpp"

namespace tether::detail {

static std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

void write_trace(const std::string& path, const Runners& runners,
                 const std::vector<std::string>& thread_names) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write trace file '" + path + "'");
  int64_t t0 = INT64_MAX;
  for (const auto& r : runners)
    for (const auto& e : r->trace) t0 = std::min(t0, e.start_ns);
  f << "{\"displayTimeUnit\":\"ms\",\"traceEvents\":[\n";
  bool first = true;
  std::set<int> threads;
  char buf[128];
  for (const auto& r : runners) {
    std::string name = json_escape(r->gn.desc.name);
    std::string cat = json_escape(r->gn.desc.plugin);
    for (const auto& e : r->trace) {
      snprintf(buf, sizeof buf, "\"ts\":%.3f,\"dur\":%.3f,\"pid\":1,\"tid\":%d}",
               (e.start_ns - t0) / 1e3, e.dur_ns / 1e3, e.thread);
      f << (first ? "" : ",\n") << "{\"name\":\"" << name << "\",\"cat\":\"" << cat
        << "\",\"ph\":\"X\"," << buf;
      first = false;
      threads.insert(e.thread);
    }
  }
  // Threads by the scheduler's names (a source, a named thread, a pool worker), else by a node
  // that ran on them.
  std::map<int, std::string> names;
  for (int t : threads)
    if (t >= 0 && static_cast<size_t>(t) < thread_names.size()) names[t] = thread_names[t];
  for (const auto& r : runners)
    if (threads.count(r->thread) && !names.count(r->thread)) names[r->thread] = r->gn.desc.name;
  for (const auto& [tid, name] : names) {
    f << (first ? "" : ",\n") << "{\"name\":\"thread_name\",\"ph\":\"M\",\"pid\":1,\"tid\":"
      << tid << ",\"args\":{\"name\":\"" << json_escape(name) << "\"}}";
    first = false;
  }
  f << "\n]}\n";
  if (!f) throw std::runtime_error("error writing trace file '" + path + "'");
}

}  // namespace tether::detail
