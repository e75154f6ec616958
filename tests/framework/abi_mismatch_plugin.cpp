// A plugin that claims another ABI version: the loader must refuse it, naming both versions.
#define TETHER_PLUGIN_ABI 999
#include <tether/plugin.hpp>

class FromTheFuture : public tether::Node {
 public:
  void declare(tether::Spec& s) override { s.doc("must never be created"); }
  void process(tether::Context&) override {}
};

TETHER_PLUGIN(FromTheFuture, "from_the_future")
