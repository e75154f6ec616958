// A plugin with its own message type "LayoutProbe", built twice with another layout of the
// struct (TETHER_TEST_LAYOUT 1 or 2), as a plugin built against older headers would be: the
// second file to load must be refused naming both files and both layouts. With
// TETHER_TEST_THROWING_CODECS the type is "ThrowingProbe" and its TETHER_MESSAGE_CODECS
// function throws, which must become a load error of the file, not the end of the process.
#include <tether/message_registry.hpp>
#include <tether/plugin.hpp>

#include <stdexcept>

namespace probe {
#if TETHER_TEST_LAYOUT == 1
struct Reading {
  float x = 0, y = 0;
};
#else
struct Reading {
  double x = 0, y = 0, z = 0;
};
#endif
}  // namespace probe

#ifndef TETHER_TEST_THROWING_CODECS
TETHER_MESSAGE_TYPE(probe::Reading, "LayoutProbe")
#else
TETHER_MESSAGE_TYPE(probe::Reading, "ThrowingProbe")
TETHER_MESSAGE_CODECS(register_throwing_probe) {
  throw std::runtime_error("the schema file of ThrowingProbe is missing");
}
#endif

class LayoutProbeSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("message registry test node");
    out_ = s.output<probe::Reading>("out", "probe readings");
  }
  void process(tether::Context&) override {}

 private:
  tether::Output<probe::Reading> out_;
};

TETHER_PLUGIN(LayoutProbeSource, TETHER_TEST_PLUGIN_NAME)
