// Base64 (RFC 4648, with padding): how JSON messages carry bytes (JSON schema
// "contentEncoding": "base64", as in foxglove.CompressedImage).
#pragma once

#include <cstddef>
#include <string>

namespace tether::msgs {

std::string base64_encode(const void* data, std::size_t size);
/// Throws std::invalid_argument for characters outside the alphabet or a bad length.
std::string base64_decode(const std::string& text);

}  // namespace tether::msgs
