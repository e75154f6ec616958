// Fuzz target: the ETH/UCY trajectory reader (plugins/fit/lib/eth_trajectories.cpp), with the
// frame rate derived and given, and the normalisation `tether fit kalman` runs next. Bad data
// is an InputError naming the file and line; anything else is a finding.
#include <cstdint>

#include "fuzz_support.hpp"
#include "track_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tether::fit;
  const std::string path = tether_fuzz::scratch_file("eth.txt", data, size);
  EthOptions given;
  given.fps = 25;
  for (const EthOptions& options : {EthOptions{}, given}) {
    try {
      TrackSet set = read_eth(path, options);
      (void)normalise_tracks(std::move(set), 2.0);
    } catch (const InputError&) {
    }
  }
  return 0;
}
