// A plugin that calls a function nothing defines. Built as a plain module, without
// --no-undefined, on purpose: it links, and dlopen (RTLD_NOW) must refuse it, naming the symbol.
#include <tether/plugin.hpp>

namespace tether_test {
int missing_on_purpose(int count, double scale);  // declared, never defined anywhere
}

class CallsAMissingFunction : public tether::Node {
 public:
  void declare(tether::Spec& s) override { s.doc("must never be created"); }
  void process(tether::Context&) override { tether_test::missing_on_purpose(1, 2.0); }
};

TETHER_PLUGIN(CallsAMissingFunction, "calls_a_missing_function")
