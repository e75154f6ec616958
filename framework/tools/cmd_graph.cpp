// run, check and dot: the subcommands that take a graph file (dot --png: graph_png.cpp).
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>

#include "graph_png.hpp"
#include "tether/cli.hpp"
#if __has_include("tether/framework_messages.hpp")
#include "tether/framework_messages.hpp"
#define TETHER_HAVE_FRAMEWORK_MESSAGES 1
#endif
#include "tether/graph.hpp"
#include "tether/runtime.hpp"

namespace tether::cli {
namespace {

struct GraphArgs {
  std::string file;
  std::vector<std::string> sets;
  std::string machine;
};

void add_graph_args(CLI::App* c, GraphArgs& a, const char* machine_help) {
  c->add_option("graph", a.file, "graph file (YAML)")->required();
  c->add_option("--set", a.sets, "override a parameter: node.param=value (repeatable)");
  c->add_option("--machine", a.machine, machine_help);
}

/// Loads, overrides and validates (the whole graph, then the part of --machine); prints every
/// problem and exits 2 on any.
std::unique_ptr<Graph> load_or_exit(const GraphArgs& a) {
  load_plugins();
#ifdef TETHER_HAVE_FRAMEWORK_MESSAGES
  register_framework_messages();  // the ROS 2 forms cross-machine edges go as
#endif
  Diagnostics d;
  auto g = load_graph_for_machine(a.file, a.sets, a.machine, PluginRegistry::global(), d);
  if (!g) {
    std::cerr << d.format();
    std::cerr << d.items().size() << (d.items().size() == 1 ? " error" : " errors") << " in "
              << a.file << "\n";
    fail(2);
  }
  return g;
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto args = std::make_shared<GraphArgs>();
  auto opts = std::make_shared<RunOptions>();
  auto stats = std::make_shared<bool>(false);
  auto* c = app.add_subcommand("run", "validate and run a graph");
  add_graph_args(c, *args,
                 "run only this machine's nodes of a graph split across machines (machine: in "
                 "the graph file); its edges to other machines go over DDS");
  c->add_flag("--deterministic", opts->deterministic,
              "one thread, lossless, topological order: identical outputs for identical inputs");
  c->add_flag("--stats", *stats, "print per-node and per-edge statistics at the end");
  c->add_option("--trace", opts->trace_path, "write a Chrome trace-event JSON file");
  c->add_option("--watchdog", opts->watchdog_s, "report a node stuck this many seconds (0: off)")
      ->capture_default_str();
  c->add_option("--workers", opts->workers,
                "real-time: threads of the pool shared by nodes without a thread of their own "
                "(0: one per core; -1: a thread per node)")
      ->capture_default_str()
      ->check(CLI::Range(-1, 1024));
  for (const auto& ext : run_extensions()) ext.add_options(*c);  // --live (plugins/live)
  c->callback([=] {
    if (opts->deterministic && !args->machine.empty()) {
      spdlog::error("--deterministic with --machine: a deterministic run needs the whole graph "
                    "in one process (the other machines' messages come when they come); run "
                    "`tether run {} --deterministic` without --machine",
                    args->file);
      fail(2);
    }
    auto g = load_or_exit(*args);
    Runtime rt(*g);
    std::vector<std::shared_ptr<void>> beside;  // released after the run
    for (const auto& ext : run_extensions())
      if (auto h = ext.attach(rt, *opts, args->file)) beside.push_back(std::move(h));
    install_signal_handlers(&rt);
    spdlog::info("running {}{} ({} nodes, {} edges, {} scheduler)", args->file,
                 g->machine.empty() ? "" : " on machine " + g->machine, g->nodes.size(),
                 g->edges.size(), opts->deterministic ? "deterministic" : "real-time");
    if (!g->machine.empty()) {
      std::string others;
      for (const auto& m : g->machines)
        if (m != g->machine) others += (others.empty() ? "" : ", ") + m;
      spdlog::info("machine {}: its sources start once the other machines ({}) read its topics "
                   "(start `tether run {} --machine NAME` there; up to 60 s)",
                   g->machine, others, args->file);
    }
    RunResult r = rt.run(*opts);
    install_signal_handlers(nullptr);
    beside.clear();
    if (*stats) {
      std::cerr << r.stats_table();
      if (opts->deterministic)
        std::cerr << "end-to-end latency: not measured in deterministic runs (no real time)\n";
    }
    if (!opts->trace_path.empty()) spdlog::info("trace written to {}", opts->trace_path);
    if (!r.ok) {
      spdlog::error("{}", r.error);
    } else {
      spdlog::info("{} after {:.2f} s", r.interrupted ? "stopped" : "finished", r.wall_s);
    }
    if (r.exit_code() != 0) fail(r.exit_code());
  });
});

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto args = std::make_shared<GraphArgs>();
  auto* c = app.add_subcommand("check", "validate a graph without running it");
  add_graph_args(c, *args,
                 "also check this machine's part of a graph split across machines (with the "
                 "DDS nodes of its cross-machine edges)");
  c->callback([=] {
    auto g = load_or_exit(*args);
    std::cout << args->file << ": ok (" << g->nodes.size() << " nodes, " << g->edges.size()
              << " edges";
    if (!g->machine.empty()) {
      std::cout << " on machine " << g->machine;
    } else if (!g->machines.empty()) {
      std::cout << "; machines:";
      for (const auto& m : g->machines) {
        size_t n = 0;
        for (const auto& node : g->nodes) n += node.desc.machine == m;
        std::cout << " " << m << " (" << n << (n == 1 ? " node)" : " nodes)");
      }
      std::cout << ", " << machine_links(*g).size() << " DDS topics";
    }
    std::cout << ")\n";
  });
});

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto args = std::make_shared<GraphArgs>();
  auto out = std::make_shared<std::string>();
  auto png = std::make_shared<std::string>();
  auto* c = app.add_subcommand("dot", "print a graph in Graphviz dot format, or draw it as PNG");
  add_graph_args(c, *args,
                 "draw only this machine's part of a graph split across machines, with the DDS "
                 "nodes of its cross-machine edges");
  c->add_option("-o,--output", *out, "write to this file instead of stdout");
  c->add_option("--png", *png,
                "draw the graph into this PNG file (no Graphviz needed; the live page's "
                "layout); the dot text is then written only with -o");
  c->callback([=] {
    auto g = load_or_exit(*args);
    if (!png->empty()) {
      try {
        const GraphPicture pic = write_graph_png(*g, *png);
        spdlog::info("wrote {} ({}x{}, {} nodes)", *png, pic.image.cols, pic.image.rows,
                     pic.boxes.size());
      } catch (const std::exception& e) {
        spdlog::error("{}", e.what());
        fail(1);
      }
      if (out->empty()) return;
    }
    if (out->empty()) {
      std::cout << g->to_dot();
    } else {
      std::ofstream f(*out);
      f << g->to_dot();
      if (!f) {
        spdlog::error("cannot write {}", *out);
        fail(1);
      }
    }
  });
});

}  // namespace tether::cli
