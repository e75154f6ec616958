// The two nodes of docs/writing-plugins.md ("A sink, and a node that changes what it
// received"), compiled and tested by tests/docs.
#include <fstream>
#include <stdexcept>
#include <string>

#include <tether/plugin.hpp>
#include <tether/types.hpp>

class CentreShift : public tether::Node {  // moves every target by a fixed offset
 public:
  void declare(tether::Spec& s) override {
    in_ = s.input<tether::Target>("target", "tracked target");
    out_ = s.output<tether::Target>("target", "the same target, shifted");
    s.param("dx", &dx_, 0.0, "px to the right").dynamic();
  }
  void process(tether::Context& ctx) override {
    tether::Target t = *ctx.get(in_);  // a copy: the input stays as other nodes see it
    t.center.x += dx_;
    t.box.x += dx_;
    ctx.send(out_, std::move(t));      // a new message with the input's stamp
  }

 private:
  tether::Input<tether::Target> in_;
  tether::Output<tether::Target> out_;
  double dx_;
};

class CentreLog : public tether::Node {  // writes one line per target, closes at the end
 public:
  void declare(tether::Spec& s) override {
    in_ = s.input<tether::Target>("target", "targets to log");
    s.param("path", &path_, "centres.txt", "file to write");
  }
  void start(const tether::Params&) override {
    out_.open(path_);
    if (!out_) throw std::runtime_error("cannot write '" + path_ + "'; check the folder exists");
  }
  void process(tether::Context& ctx) override {
    auto t = ctx.get(in_);
    out_ << ctx.stamp_ns() << ' ' << t->center.x << ' ' << t->center.y << '\n';
    out_.flush();  // a killed run keeps every line written so far
  }
  void stop() override { out_.close(); }

 private:
  tether::Input<tether::Target> in_;
  std::string path_;
  std::ofstream out_;
};

TETHER_PLUGIN(CentreShift, "doc_centre_shift")
TETHER_PLUGIN(CentreLog, "doc_centre_log")
