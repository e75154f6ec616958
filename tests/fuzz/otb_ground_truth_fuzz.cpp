// Fuzz target: the OTB ground-truth parser (plugins/video/lib/otb_sequence.cpp), alone and as
// OtbSequence::load reads it beside a folder of images. A bad file is a std::runtime_error
// naming it; anything else is a finding.
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "fuzz_support.hpp"
#include "otb_sequence.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace fs = std::filesystem;
  // A sequence of three (empty) images: load() lists them, it does not decode them.
  static const fs::path seq = [] {
    const fs::path d = tether_fuzz::scratch_dir() / "otb";
    fs::create_directories(d / "img");
    for (const char* f : {"0001.jpg", "0002.jpg", "0003.jpg"})
      tether_fuzz::write_file(d / "img" / f, nullptr, 0);
    return d;
  }();
  const std::string path = tether_fuzz::write_file(seq / "groundtruth_rect.txt", data, size);
  try {
    const auto boxes = tether::video::OtbSequence::parse_ground_truth(path);
    for (const auto& b : boxes)
      if ((std::isfinite(b.width) && b.width < 0) || (std::isfinite(b.height) && b.height < 0))
        __builtin_trap();  // documented: negative sizes are refused
  } catch (const std::runtime_error&) {
  }
  try {
    const auto s = tether::video::OtbSequence::load(seq.string());
    if (s.truth.size() > s.frames.size()) __builtin_trap();
    for (size_t i = 0; i <= s.truth.size(); ++i) (void)s.has_truth(i);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
