#include "log_integrity.hpp"

#include <filesystem>

#include "track_data.hpp"

namespace tether::fit {

std::string log_integrity_note(const std::string& path, const record::McapReader& reader) {
  const record::McapStatus& st = reader.status();
  if (st.complete) return "";
  const size_t read = reader.messages().size(), intact = st.intact_messages;
  if (!st.damaged)
    return path + ": " + st.describe(read) + "; fitting its readable part";
  const std::string where = "damaged log: " + st.problem + "; read " + std::to_string(read) +
                            " messages up to byte " + std::to_string(st.readable_bytes) +
                            " of " + std::to_string(st.file_size);
  if (intact == 0)
    throw InputError(path, 0,
                     where + ". No CRC that matched vouches for any of its messages (an "
                             "unchunked log has only the data section's; a chunked one its "
                             "chunks' before the damage), so the damage may be in any of them "
                             "and a fit could be silently wrong: not fitting it. `tether log "
                             "info` shows the log; refit from an undamaged copy");
  if (st.data_crc_checked)
    return path + ": " + where + "; the damage is past the messages (the data section CRC " +
           "matches): fitting all " + std::to_string(read);
  return path + ": " + where + "; fitting only the " + std::to_string(intact) +
         " messages before the damage (in chunks whose CRC matches)" +
         (read > intact ? ", leaving out the other " + std::to_string(read - intact) + " read"
                        : "") +
         "; nothing after byte " + std::to_string(st.readable_bytes) + " is read";
}

void refuse_partial_magic(const std::string& path) {
  if (record::mcap_magic(path) != record::McapMagic::Partial) return;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  throw InputError(path, 0,
                   "truncated log: the file ends inside its MCAP magic (" +
                       (ec ? std::string("fewer than 8") : std::to_string(size) + " of 8") +
                       " bytes), so it holds no messages");
}

}  // namespace tether::fit
