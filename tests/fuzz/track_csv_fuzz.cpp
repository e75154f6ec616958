// Fuzz target: the CSV track reader (plugins/fit/lib/csv_table.cpp, track_csv.cpp), its
// format sniffing and the normalisation `tether fit kalman` runs next. Bad data is an
// InputError naming the file and line; anything else is a finding.
#include <cstdint>

#include "csv_table.hpp"
#include "fuzz_support.hpp"
#include "track_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace tether::fit;
  const std::string path = tether_fuzz::scratch_file("tracks.csv", data, size);
  try {
    const CsvTable t = CsvTable::read(path);
    for (size_t r = 0; r < t.rows(); ++r)
      for (size_t c = 0; c < t.header().size(); ++c) {
        (void)t.cell(r, static_cast<int>(c));
        try {
          (void)t.number(r, static_cast<int>(c));
        } catch (const InputError&) {
        }
      }
  } catch (const InputError&) {
  }
  try {
    (void)sniff_track_format(path);
  } catch (const InputError&) {
  }
  try {
    TrackSet set = read_track_csv(path);
    (void)normalise_tracks(std::move(set), 1.0);
  } catch (const InputError&) {
  }
  return 0;
}
