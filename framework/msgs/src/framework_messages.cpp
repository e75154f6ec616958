#include "tether/framework_messages.hpp"

#include <mutex>

namespace tether {

void register_framework_messages() {
  static std::once_flag once;
  std::call_once(once, [] {
    MessageRegistry& registry = MessageRegistry::global();
    register_framework_json(registry);
    register_framework_ros2(registry);
  });
}

}  // namespace tether
