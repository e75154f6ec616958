#include "packet_codec.hpp"

#include <exception>

#include <tether/framework_messages.hpp>

namespace tether::record {

namespace {

const MessageRegistry& registry() {
  register_framework_messages();
  return MessageRegistry::global();
}

std::string recordable_list() {
  std::string s;
  for (const std::string& t : recordable_types()) s += (s.empty() ? "" : ", ") + t;
  return s;
}

const JsonCodec& json_form(const std::string& type, const char* what) {
  const MessageType* t = registry().find(type);
  if (!t || !t->json)
    throw CodecError("messages of type '" + type + "' cannot be " + what +
                     " (types with a JSON form: " + recordable_list() +
                     "; a plugin adds its own with TETHER_MESSAGE_CODECS)");
  return *t->json;
}

}  // namespace

std::vector<std::string> recordable_types() { return registry().json_types(); }

bool is_recordable(const std::string& type) {
  const MessageType* t = registry().find(type);
  return t && t->json && t->json->encode && t->json->schema;
}

bool is_decodable(const std::string& type) {
  const MessageType* t = registry().find(type);
  return t && t->json && t->json->decode;
}

ChannelEncoding channel_encoding(const std::string& type, const CodecOptions& options) {
  const JsonCodec& codec = json_form(type, "recorded");
  if (!codec.schema || !codec.encode)
    throw CodecError("messages of type '" + type + "' are only read, not written, as JSON");
  const JsonSchema s = codec.schema(options);
  ChannelEncoding e;
  e.schema_name = s.name;
  e.schema_encoding = s.encoding;
  e.schema_text = s.text;
  return e;
}

std::string encode_packet(const Packet& p, const CodecOptions& options) {
  const JsonCodec& codec = json_form(p.type(), "recorded");
  if (!codec.encode)
    throw CodecError(std::string("messages of type '") + p.type() +
                     "' are only read, not written, as JSON");
  try {
    return codec.encode(p, options);
  } catch (const CodecError&) {
    throw;
  } catch (const std::exception& e) {  // a plugin's encoder failing some other way
    throw CodecError(std::string("the JSON encoder of ") + p.type() + " failed: " + e.what());
  }
}

Packet decode_packet(const std::string& type, const std::string& data, int64_t stamp_ns) {
  const JsonCodec& codec = json_form(type, "decoded");
  if (!codec.decode)
    throw CodecError("messages of type '" + type + "' are only written, not read, as JSON");
  try {
    return codec.decode(data, stamp_ns);
  } catch (const CodecError&) {
    throw;
  } catch (const std::exception& e) {
    throw CodecError("the JSON decoder of " + type + " failed: " + e.what());
  }
}

std::string channel_tether_type(const McapChannel& channel, const McapSchema* schema) {
  auto it = channel.metadata.find("tether_type");
  if (it != channel.metadata.end()) return it->second;
  if (!schema) return "";
  const MessageType* t = registry().find_by_schema(schema->name);
  return t ? t->name : "";
}

}  // namespace tether::record
