#include "rosbag2.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <tether/framework_messages.hpp>

namespace tether::record::rosbag2 {

namespace fs = std::filesystem;

namespace {

// rmw's "infinite" duration as rosbag2 writes it.
void infinite(YAML::Emitter& e, const char* key) {
  e << YAML::Key << key << YAML::Value << YAML::BeginMap << YAML::Key << "sec" << YAML::Value
    << 9223372036LL << YAML::Key << "nsec" << YAML::Value << 854775807LL << YAML::EndMap;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

uint64_t ns_of(const YAML::Node& n, const char* key, const char* field, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v || !v.IsMap() || !v[field])
    throw McapError(where + ": key '" + key + "' needs '" + field + "' (rosbag2 metadata)");
  return v[field].as<uint64_t>();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// "sensor_msgs/msg/Image" and "sensor_msgs/Image" name one message.
std::string short_type(std::string t) {
  const auto msg = t.find("/msg/");
  if (msg != std::string::npos) t.erase(msg, 4);
  return t;
}

// One .msg line as compared: comments gone, blanks collapsed, field types without package.
std::string normal_line(const std::string& raw) {
  std::string line = raw;
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.erase(hash);
  std::istringstream words(trim(line));
  std::string type, rest, w;
  if (!(words >> type)) return "";
  while (words >> w) rest += " " + w;
  std::string base = type, suffix;
  const auto bracket = base.find('[');
  if (bracket != std::string::npos) {
    suffix = base.substr(bracket);
    base.erase(bracket);
  }
  const auto slash = base.rfind('/');
  if (slash != std::string::npos) base = base.substr(slash + 1);
  // builtin_interfaces/Time and Duration: some writers give them as the primitives time and
  // duration (@foxglove/rosmsg does).
  if (base == "Time" || base == "Duration") base[0] = static_cast<char>(base[0] - 'A' + 'a');
  // Constants: "uint8 A=1" and "uint8 A = 1" alike.
  for (size_t at; (at = rest.find(" =")) != std::string::npos;) rest.erase(at, 1);
  for (size_t at; (at = rest.find("= ")) != std::string::npos;) rest.erase(at + 1, 1);
  return base + suffix + rest;
}

// Each message of a definition by short type name: its normalised lines.
std::map<std::string, std::vector<std::string>> blocks(const std::string& def,
                                                       const std::string& root) {
  std::map<std::string, std::vector<std::string>> out;
  std::string current = short_type(root);
  std::istringstream in(def);
  std::string line;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (t.size() >= 80 && t.find_first_not_of('=') == std::string::npos) continue;
    if (t.rfind("MSG:", 0) == 0) {
      current = short_type(trim(t.substr(4)));
      out[current];
      continue;
    }
    const std::string n = normal_line(line);
    if (!n.empty()) out[current].push_back(n);
  }
  return out;
}

}  // namespace

std::string offered_qos_profiles(const Qos& q) {
  // Numbers as rmw's enums: history keep_last 1; reliability reliable 1, best_effort 2;
  // durability transient_local 1, volatile 2; liveliness automatic 1.
  YAML::Emitter e;
  e << YAML::BeginSeq << YAML::BeginMap;
  e << YAML::Key << "history" << YAML::Value << 1;
  e << YAML::Key << "depth" << YAML::Value << q.depth;
  e << YAML::Key << "reliability" << YAML::Value << (q.reliable ? 1 : 2);
  e << YAML::Key << "durability" << YAML::Value << (q.transient_local ? 1 : 2);
  infinite(e, "deadline");
  infinite(e, "lifespan");
  e << YAML::Key << "liveliness" << YAML::Value << 1;
  infinite(e, "liveliness_lease_duration");
  e << YAML::Key << "avoid_ros_namespace_conventions" << YAML::Value << false;
  e << YAML::EndMap << YAML::EndSeq;
  return e.c_str();
}

std::string metadata_yaml(const BagInfo& b, bool wrapped) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  if (wrapped) e << YAML::Key << "rosbag2_bagfile_information" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "version" << YAML::Value << b.version;
  e << YAML::Key << "storage_identifier" << YAML::Value << b.storage_identifier;
  e << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
    << YAML::Value << b.duration_ns << YAML::EndMap;
  e << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
    << "nanoseconds_since_epoch" << YAML::Value << b.starting_time_ns << YAML::EndMap;
  e << YAML::Key << "message_count" << YAML::Value << b.message_count;
  e << YAML::Key << "topics_with_message_count" << YAML::Value << YAML::BeginSeq;
  for (const TopicInfo& t : b.topics) {
    e << YAML::BeginMap << YAML::Key << "topic_metadata" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << t.name;
    e << YAML::Key << "type" << YAML::Value << t.type;
    e << YAML::Key << "serialization_format" << YAML::Value << t.serialization_format;
    e << YAML::Key << "offered_qos_profiles" << YAML::Value << YAML::DoubleQuoted
      << t.offered_qos_profiles;
    e << YAML::Key << "type_description_hash" << YAML::Value << YAML::DoubleQuoted
      << t.type_description_hash;
    e << YAML::EndMap;
    e << YAML::Key << "message_count" << YAML::Value << t.message_count << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "compression_format" << YAML::Value << YAML::DoubleQuoted
    << b.compression_format;
  e << YAML::Key << "compression_mode" << YAML::Value << YAML::DoubleQuoted << b.compression_mode;
  e << YAML::Key << "relative_file_paths" << YAML::Value << YAML::BeginSeq;
  for (const std::string& p : b.relative_file_paths) e << p;
  e << YAML::EndSeq;
  e << YAML::Key << "files" << YAML::Value << YAML::BeginSeq;
  for (const FileInfo& f : b.files) {
    e << YAML::BeginMap << YAML::Key << "path" << YAML::Value << f.path;
    e << YAML::Key << "starting_time" << YAML::Value << YAML::BeginMap << YAML::Key
      << "nanoseconds_since_epoch" << YAML::Value << f.starting_time_ns << YAML::EndMap;
    e << YAML::Key << "duration" << YAML::Value << YAML::BeginMap << YAML::Key << "nanoseconds"
      << YAML::Value << f.duration_ns << YAML::EndMap;
    e << YAML::Key << "message_count" << YAML::Value << f.message_count << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "custom_data" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : b.custom_data) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "ros_distro" << YAML::Value << b.ros_distro;
  if (wrapped) e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

BagInfo parse_metadata_yaml(const std::string& text, const std::string& where) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw McapError(where + ": not YAML: " + e.what());
  }
  YAML::Node n = root && root.IsMap() && root["rosbag2_bagfile_information"]
                     ? root["rosbag2_bagfile_information"]
                     : root;
  if (!n || !n.IsMap())
    throw McapError(where + ": no 'rosbag2_bagfile_information' mapping (not rosbag2 metadata)");
  BagInfo b;
  try {
    auto need = [&](const char* key) {
      if (!n[key]) throw McapError(where + ": rosbag2 metadata lacks key '" + key + "'");
      return n[key];
    };
    b.version = need("version").as<int>();
    b.storage_identifier = need("storage_identifier").as<std::string>();
    b.duration_ns = ns_of(n, "duration", "nanoseconds", where);
    b.starting_time_ns = ns_of(n, "starting_time", "nanoseconds_since_epoch", where);
    b.message_count = need("message_count").as<uint64_t>();
    for (const YAML::Node& t : need("topics_with_message_count")) {
      const YAML::Node m = t["topic_metadata"];
      if (!m) throw McapError(where + ": a topic lacks 'topic_metadata'");
      TopicInfo ti;
      ti.name = m["name"].as<std::string>();
      ti.type = m["type"].as<std::string>();
      ti.serialization_format = m["serialization_format"] ? m["serialization_format"].as<std::string>() : "";
      if (m["offered_qos_profiles"] && m["offered_qos_profiles"].IsScalar())
        ti.offered_qos_profiles = m["offered_qos_profiles"].as<std::string>();
      if (m["type_description_hash"]) ti.type_description_hash = m["type_description_hash"].as<std::string>();
      ti.message_count = t["message_count"] ? t["message_count"].as<uint64_t>() : 0;
      b.topics.push_back(std::move(ti));
    }
    if (n["compression_format"]) b.compression_format = n["compression_format"].as<std::string>();
    if (n["compression_mode"]) b.compression_mode = n["compression_mode"].as<std::string>();
    for (const YAML::Node& p : need("relative_file_paths"))
      b.relative_file_paths.push_back(p.as<std::string>());
    if (n["files"] && n["files"].IsSequence())
      for (const YAML::Node& f : n["files"]) {
        FileInfo fi;
        fi.path = f["path"].as<std::string>();
        fi.starting_time_ns = ns_of(f, "starting_time", "nanoseconds_since_epoch", where);
        fi.duration_ns = ns_of(f, "duration", "nanoseconds", where);
        fi.message_count = f["message_count"].as<uint64_t>();
        b.files.push_back(std::move(fi));
      }
    if (n["custom_data"] && n["custom_data"].IsMap())
      for (const auto& kv : n["custom_data"])
        b.custom_data[kv.first.as<std::string>()] = kv.second.as<std::string>();
    if (n["ros_distro"]) b.ros_distro = n["ros_distro"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw McapError(where + ": rosbag2 metadata does not read: " + e.what());
  }
  return b;
}

bool is_bag_folder_path(const std::string& path) {
  return fs::path(path).extension() != ".mcap";
}

std::string bag_file_path(const std::string& folder) {
  fs::path f(folder);
  if (!f.has_filename()) f = f.parent_path();  // "bag/" names folder "bag"
  return (f / (f.filename().string() + "_0.mcap")).string();
}

std::string metadata_path(const std::string& folder) {
  return (fs::path(folder) / "metadata.yaml").string();
}

std::vector<std::string> bag_files(const std::string& path, BagInfo* info, bool* has_metadata) {
  if (has_metadata) *has_metadata = false;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return {path};
  const fs::path meta = metadata_path(path);
  std::vector<std::string> files;
  if (fs::exists(meta, ec)) {
    BagInfo b = parse_metadata_yaml(read_text(meta), meta.string());
    if (b.storage_identifier != "mcap")
      throw McapError(meta.string() + ": storage_identifier '" + b.storage_identifier +
                      "': tether reads MCAP bags only (convert with `ros2 bag convert` to mcap)");
    for (const std::string& f : b.relative_file_paths) {
      fs::path p = fs::path(path) / f;
      if (!fs::exists(p, ec) && fs::exists(fs::path(path) / fs::path(f).filename(), ec))
        p = fs::path(path) / fs::path(f).filename();  // older bags list "DIR/DIR_0.mcap"
      files.push_back(p.string());
    }
    if (has_metadata) *has_metadata = true;
    if (info) *info = std::move(b);
    if (files.empty()) throw McapError(meta.string() + ": lists no files (relative_file_paths)");
    return files;
  }
  for (const auto& e : fs::directory_iterator(path, ec))
    if (e.path().extension() == ".mcap") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw McapError("'" + path + "' is a folder without metadata.yaml or .mcap files (not a "
                    "rosbag2 bag); give an .mcap file or a bag folder");
  return files;
}

std::vector<std::pair<std::string, const Ros2Codec*>> ros2_readers(const McapChannel& channel,
                                                                   const McapSchema* schema) {
  std::vector<std::pair<std::string, const Ros2Codec*>> out;
  if (channel.message_encoding != "cdr" || !schema || schema->name.empty()) return out;
  register_framework_messages();
  for (const auto& [type, codec] : MessageRegistry::global().find_ros2(schema->name))
    if (codec->decode) out.emplace_back(type->name, codec);
  return out;
}

std::string compare_definitions(const std::string& in_file, const std::string& ours,
                                const std::string& root) {
  const auto theirs = blocks(in_file, root);
  const auto mine = blocks(ours, root);
  for (const auto& [name, lines] : mine) {
    auto it = theirs.find(name);
    if (it == theirs.end()) continue;  // a writer may leave out a dependency's text
    for (const std::string& l : lines)
      if (std::find(it->second.begin(), it->second.end(), l) == it->second.end())
        return name + ": field '" + l + "' is not in the file's definition";
    for (const std::string& l : it->second)
      if (std::find(lines.begin(), lines.end(), l) == lines.end())
        return name + ": the file's definition has field '" + l + "', tether's does not";
    if (lines != it->second) return name + ": the fields are in another order";
  }
  return "";
}

BagWriter::BagWriter(const std::string& path, McapWriterOptions options, std::string ros_distro)
    : path_(path), ros_distro_(std::move(ros_distro)), folder_(is_bag_folder_path(path)) {
  std::error_code ec;
  if (folder_) {
    fs::create_directories(path, ec);
    if (!fs::is_directory(path, ec))
      throw McapError("cannot create bag folder '" + path + "'" +
                      (ec ? ": " + ec.message() : std::string(": a file of that name is there")));
    fs::remove(metadata_path(path), ec);  // an older recording's; this one's comes at close()
    mcap_path_ = bag_file_path(path);
  } else {
    const fs::path p(path);
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
    mcap_path_ = path;
  }
  options.profile = "ros2";
  writer_ = std::make_unique<McapWriter>(mcap_path_, std::move(options));
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const std::exception&) {  // a destructor must not throw; the chunks written stay
  }
}

uint16_t BagWriter::add_topic(const std::string& topic, const std::string& ros_type,
                              const std::string& definition, const Qos& qos) {
  TopicInfo t;
  t.name = topic;
  t.type = ros_type;
  t.offered_qos_profiles = offered_qos_profiles(qos);
  const uint16_t schema = writer_->add_schema(ros_type, "ros2msg", definition);
  const uint16_t id = writer_->add_channel(
      schema, topic, "cdr",
      {{"offered_qos_profiles", t.offered_qos_profiles}, {"topic_type_hash", ""}});
  if (topics_.size() <= id) topics_.resize(id + 1u);
  topics_[id] = std::move(t);
  return id;
}

void BagWriter::write(uint16_t channel, uint32_t sequence, uint64_t log_time,
                      const std::string& cdr) {
  writer_->write_message(channel, sequence, log_time, log_time, cdr);
}

BagInfo BagWriter::info() const {
  BagInfo b;
  b.ros_distro = ros_distro_;
  b.message_count = writer_->message_count();
  b.starting_time_ns = writer_->start_time();
  b.duration_ns = writer_->end_time() - writer_->start_time();
  for (size_t i = 0; i < topics_.size(); ++i) {
    TopicInfo t = topics_[i];
    auto n = writer_->channel_counts().find(static_cast<uint16_t>(i));
    t.message_count = n == writer_->channel_counts().end() ? 0 : n->second;
    b.topics.push_back(std::move(t));
  }
  const std::string file = fs::path(mcap_path_).filename().string();
  b.relative_file_paths = {file};
  b.files = {{file, b.starting_time_ns, b.duration_ns, b.message_count}};
  return b;
}

void BagWriter::close() {
  if (closed_) return;
  closed_ = true;
  const BagInfo b = info();
  const std::string yaml = metadata_yaml(b, true);
  // As rosbag2_storage_mcap: the metadata (unwrapped) and the distribution, in the file.
  writer_->add_metadata("rosbag2", {{"serialized_metadata", metadata_yaml(b, false)},
                                    {"ROS_DISTRO", ros_distro_},
                                    {"ros_distro", ros_distro_}});
  writer_->close();
  if (folder_) {
    const std::string meta = metadata_path(path_);
    std::ofstream out(meta, std::ios::binary | std::ios::trunc);
    out << yaml;
    out.close();
    if (!out) throw McapError("cannot write '" + meta + "' (the bag's .mcap file is complete)");
  }
}

}  // namespace tether::record::rosbag2
