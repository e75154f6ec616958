#include "tether/message_registry.hpp"

#include <cxxabi.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

namespace tether {

namespace {
std::string demangle(const std::string& mangled) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(
      abi::__cxa_demangle(mangled.c_str(), nullptr, nullptr, &status), std::free);
  return status == 0 && name ? std::string(name.get()) : mangled;
}
}  // namespace

std::string MessageLayout::describe() const {
  return fmt::format("{} ({} bytes, align {})", demangle(cxx_type), size, align);
}

const Ros2Codec* MessageType::ros2_form(std::string_view ros_type) const {
  for (const auto& c : ros2)
    if (c.ros_type == ros_type) return &c;
  return nullptr;
}

const Ros2Codec* MessageType::default_ros2_out() const {
  for (const auto& c : ros2)
    if (c.encode) return &c;
  return nullptr;
}

MessageRegistry& MessageRegistry::global() {
  static MessageRegistry registry;
  return registry;
}

MessageType* MessageRegistry::entry(const std::string& name, const MessageLayout& layout) {
  for (auto& t : types_) {
    if (t.name != name) continue;
    if (t.layout != layout) {
      errors_.push_back(fmt::format(
          "message type '{}' is registered by {} as {} and by {} as {}: two structs share the "
          "name. Give one of them another name in TETHER_MESSAGE_TYPE, or rebuild the older "
          "plugin against the current headers",
          name, t.registered_by, t.layout.describe(), loading_file_, layout.describe()));
      return nullptr;
    }
    return &t;
  }
  MessageType t;
  t.name = name;
  t.layout = layout;
  t.registered_by = loading_file_;
  types_.push_back(std::move(t));
  return &types_.back();
}

void MessageRegistry::add_json(const std::string& name, const MessageLayout& layout,
                               JsonCodec codec) {
  std::lock_guard lock(mutex_);
  if (MessageType* t = entry(name, layout)) t->json = std::move(codec);
}

void MessageRegistry::add_ros2(const std::string& name, const MessageLayout& layout,
                               Ros2Codec codec) {
  std::lock_guard lock(mutex_);
  MessageType* t = entry(name, layout);
  if (!t) return;
  for (auto& c : t->ros2)
    if (c.ros_type == codec.ros_type) {
      c = std::move(codec);
      return;
    }
  t->ros2.push_back(std::move(codec));
}

const MessageType* MessageRegistry::find(std::string_view name) const {
  std::lock_guard lock(mutex_);
  for (const auto& t : types_)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> MessageRegistry::names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& t : types_) out.push_back(t.name);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> MessageRegistry::json_types() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& t : types_)
    if (t.json) out.push_back(t.name);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> MessageRegistry::ros2_types() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& t : types_)
    if (!t.ros2.empty()) out.push_back(t.name);
  std::sort(out.begin(), out.end());
  return out;
}

const MessageType* MessageRegistry::find_by_schema(std::string_view schema) const {
  std::lock_guard lock(mutex_);
  // A type that names the schema among those it reads wins over one that only writes it
  // (foxglove.RawImage: Image, which reads every encoding, not DepthImage), whatever the order
  // the types were registered in.
  for (const auto& t : types_) {
    if (!t.json) continue;
    for (const auto& s : t.json->reads_schemas)
      if (s == schema) return &t;
  }
  for (const auto& t : types_) {
    if (!t.json || !t.json->schema) continue;
    try {
      if (t.json->schema({}).name == schema) return &t;
    } catch (const std::exception&) {
      // A schema that needs options it was not given names no schema by default.
    }
  }
  return nullptr;
}

std::vector<std::pair<const MessageType*, const Ros2Codec*>> MessageRegistry::find_ros2(
    std::string_view ros_type) const {
  std::lock_guard lock(mutex_);
  std::vector<std::pair<const MessageType*, const Ros2Codec*>> out;
  for (const auto& t : types_)
    for (const auto& c : t.ros2)
      if (c.ros_type == ros_type) out.emplace_back(&t, &c);
  return out;
}

std::vector<std::string> MessageRegistry::take_errors() {
  std::lock_guard lock(mutex_);
  return std::exchange(errors_, {});
}

bool MessageRegistry::run_registration(const char* what, void (*fn)(MessageRegistry&)) {
  try {
    fn(*this);
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    errors_.push_back(fmt::format("message codecs {} failed to register: {}", what, e.what()));
  } catch (...) {
    std::lock_guard lock(mutex_);
    errors_.push_back(fmt::format(
        "message codecs {} failed to register: it threw something that is not a std::exception",
        what));
  }
  return true;
}

namespace detail {
bool declare_message_layout(const char* name, std::size_t size, std::size_t align,
                            const char* cxx_type) {
  MessageRegistry& r = MessageRegistry::global();
  r.declare(name, MessageLayout{size, align, cxx_type});
  return true;
}
}  // namespace detail

void MessageRegistry::declare(const std::string& name, const MessageLayout& layout) {
  std::lock_guard lock(mutex_);
  entry(name, layout);
}

void MessageRegistry::set_loading_file(const std::string& file) {
  std::lock_guard lock(mutex_);
  loading_file_ = file;
}

}  // namespace tether
