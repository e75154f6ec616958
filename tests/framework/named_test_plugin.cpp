// A node registered under the name TETHER_TEST_PLUGIN_NAME given at build time: the loader
// tests build it several times, into several files, to make plugin names clash.
#include <tether/plugin.hpp>

#ifndef TETHER_TEST_PLUGIN_NAME
#error "build with -DTETHER_TEST_PLUGIN_NAME=\"name\""
#endif

class NamedTestPlugin : public tether::Node {
 public:
  void declare(tether::Spec& s) override { s.doc("plugin loader test node"); }
  void process(tether::Context&) override {}
};

TETHER_PLUGIN(NamedTestPlugin, TETHER_TEST_PLUGIN_NAME)
