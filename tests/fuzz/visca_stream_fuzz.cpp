// Fuzz target: bytes from a VISCA camera's serial line (hardware/visca): the reply reader fed
// in pieces of the sizes the input's first byte picks, every reply parsed (framing errors are
// ViscaFramingError, consumed with their bytes) and named. Anything else is a finding.
#include <cstdint>
#include <cstdlib>

#include "tether/hw/visca.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tether::hw::visca;
  if (size == 0) return 0;
  const size_t piece = 1 + data[0] % 32;
  ReplyReader reader;
  for (size_t at = 1; at < size; at += piece) {
    reader.push(data + at, std::min(piece, size - at));
    for (int guard = 0; guard < 100000; ++guard) {
      try {
        auto r = reader.next();
        if (!r) break;
        if (r->kind == ReplyKind::Error) (void)error_name(r->error);
        (void)hex(r->raw);
      } catch (const ViscaFramingError& e) {
        (void)hex(e.bytes);
      }
    }
    if (reader.buffered() > 4096) abort();
  }
  return 0;
}
