// The JSON schema texts of the framework's messages in logs: Foxglove's
// (framework/msgs/schemas/foxglove/, verbatim from @foxglove/schemas) and tether's own
// (schemas/tether/), embedded at build time.
#pragma once

#include <string>
#include <vector>

namespace tether::msgs {

/// The schema text for a name such as "foxglove.CompressedImage" or "tether.Target"; throws
/// std::out_of_range for an unknown name.
const std::string& schema_text(const std::string& name);
std::vector<std::string> schema_names();

}  // namespace tether::msgs
