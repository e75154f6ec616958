tether_add_cli_command(
  SOURCES main.cpp cmd_graph.cpp cmd_plugins.cpp cmd_bench_chain.cpp bench_nodes.cpp)
