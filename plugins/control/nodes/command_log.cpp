// command_log: stands in for a robot driver (those come with the hardware issue). Writes each
// VelocityCommand or PanTiltCommand it receives as a CSV row, to a file or to stderr.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "row_file.hpp"

namespace tether::control {

class CommandLog : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Driver placeholder: logs VelocityCommand / PanTiltCommand messages as CSV.");
    in_ = s.input<Any>("command", "a VelocityCommand or PanTiltCommand");
    s.param("path", &path_, "", "CSV file to write; empty: print to stderr");
    s.param("every", &every_, 1, "print every n-th message (stderr only)").range(1, 1000000);
    s.param("buffered", &buffered_, false,
            "false: each row reaches the file as it is written, so a crash or SIGKILL loses "
            "none; true: rows are written in blocks (fewer writes, a crash loses the last "
            "block)");
  }

  void start(const Params&) override {
    if (!path_.empty()) file_.open(path_, "command log", buffered_);
    write("stamp_ns,type,linear,angular,pan,tilt,pan_rate,tilt_rate,rates\n");
  }

  void process(Context& ctx) override {
    const Packet& pk = ctx.packet(in_);
    char row[256];
    if (pk.is<VelocityCommand>()) {
      auto v = pk.as<VelocityCommand>();
      std::snprintf(row, sizeof row, "%lld,velocity,%.6f,%.6f,,,,,\n",
                    static_cast<long long>(pk.stamp_ns), v->linear, v->angular);
    } else if (pk.is<PanTiltCommand>()) {
      auto c = pk.as<PanTiltCommand>();
      std::snprintf(row, sizeof row, "%lld,pan_tilt,,,%.6f,%.6f,%.6f,%.6f,%d\n",
                    static_cast<long long>(pk.stamp_ns), c->pan, c->tilt, c->pan_rate,
                    c->tilt_rate, c->rates ? 1 : 0);
    } else {
      throw std::runtime_error(std::string("command_log takes VelocityCommand or "
                                           "PanTiltCommand, got ") + pk.type());
    }
    if (!path_.empty() || count_ % every_ == 0) write(row);
    ++count_;
  }

  void stop() override { file_.close(); }

 private:
  void write(const std::string& row) {
    if (path_.empty()) std::cerr << row;
    else file_.write(row);
  }
  Input<Any> in_;
  std::string path_;
  sinks::RowFile file_;
  int every_ = 1;
  bool buffered_ = false;
  long count_ = 0;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::CommandLog, "command_log")
