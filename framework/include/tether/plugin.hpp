// Plugin registration: one TETHER_PLUGIN line per node class, in the plugin's .cpp file.
#pragma once

#include "tether/node.hpp"
#include "tether/version.hpp"

extern "C" {
/// C layout so that a plugin built against another tether can still be read and refused.
struct tether_plugin_record {
  int abi_version;  ///< first, never moves
  const char* name;
  const char* tether_version;
  const char* source_file;
  void* (*create)();  ///< returns a new tether::Node*
};
void tether_register_plugin(const tether_plugin_record* record);
}

#ifndef TETHER_PLUGIN_ABI
#define TETHER_PLUGIN_ABI TETHER_ABI_VERSION
#endif

#define TETHER_PLUGIN_CONCAT2(a, b) a##b
#define TETHER_PLUGIN_CONCAT(a, b) TETHER_PLUGIN_CONCAT2(a, b)

/// Registers node class CLASS under plugin name NAME when the shared object is loaded.
#define TETHER_PLUGIN(CLASS, NAME)                                                        \
  namespace {                                                                             \
  struct TETHER_PLUGIN_CONCAT(tether_registrar_, __LINE__) {                              \
    TETHER_PLUGIN_CONCAT(tether_registrar_, __LINE__)() {                                 \
      static const tether_plugin_record record{                                           \
          TETHER_PLUGIN_ABI, NAME, TETHER_VERSION, __FILE__,                              \
          []() -> void* { return static_cast<tether::Node*>(new CLASS()); }};  /* NOLINT */ \
      tether_register_plugin(&record);                                                    \
    }                                                                                     \
  } TETHER_PLUGIN_CONCAT(tether_registrar_instance_, __LINE__);                           \
  }
