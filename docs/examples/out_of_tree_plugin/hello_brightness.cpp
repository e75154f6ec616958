// `tether hello-brightness`: a subcommand from this package. It is built into a shared object
// of its own (tether_add_cli_command), which `tether` loads from TETHER_PLUGIN_PATH, like the
// plugins, before it reads its command line.
#include <tether/cli.hpp>
#include <tether/registry.hpp>

#include <iostream>
#include <memory>

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto min_level = std::make_shared<double>(40);
  auto* c = app.add_subcommand("hello-brightness", "say which frames image_brightness keeps");
  c->add_option("--min-level", *min_level, "darkest mean level kept (0-255)")
      ->check(CLI::Range(0.0, 255.0));
  c->callback([min_level] {
    tether::cli::load_plugins();
    const tether::PluginInfo* plugin = tether::PluginRegistry::global().find("image_brightness");
    if (!plugin) {
      std::cerr << "image_brightness is not loaded: is its folder on TETHER_PLUGIN_PATH?\n";
      tether::cli::fail(2);
    }
    std::cout << "hello from image_brightness (" << plugin->file << "): with min_level "
              << *min_level << " it keeps the frames whose mean level is at least " << *min_level
              << "\n";
  });
});
