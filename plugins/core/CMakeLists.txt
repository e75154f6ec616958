tether_add_plugin(tether_core_nodes
  SOURCES pass_through.cpp null_sink.cpp tick_source.cpp
  LIBRARIES spdlog::spdlog fmt::fmt)
