// What a fit may take from an MCAP log that is not whole, shared by `fit kalman` and
// `fit gains`: a log cut short (a crash) is fitted from its readable part; a damaged one (a
// CRC mismatch, a record that is not what it says) only from the messages a CRC vouches for,
// and not at all when none does (an unchunked log: the damage could be in any message).
#pragma once

#include <string>

#include "mcap_reader.hpp"

namespace tether::fit {

/// The note to show (stderr and report) for a log that is not complete, "" for a complete
/// one. Throws InputError naming the file when the log is damaged and no message can be
/// trusted, or when the file ends inside its MCAP magic. The messages to fit are then
/// `reader.intact_messages_of(channel)`.
std::string log_integrity_note(const std::string& path, const record::McapReader& reader);

/// InputError for a file that ends inside its MCAP magic (a log cut in its first 8 bytes);
/// no-op for other files. Readers that tell formats by content call it before they fall back
/// to text.
void refuse_partial_magic(const std::string& path);

}  // namespace tether::fit
