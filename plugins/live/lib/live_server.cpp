#include "live_server.hpp"

#ifndef ASIO_STANDALONE
#define ASIO_STANDALONE
#endif
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <spdlog/spdlog.h>

#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace tether::live {

using nlohmann::json;
using WsServer = websocketpp::server<websocketpp::config::asio>;
using websocketpp::connection_hdl;

namespace {

// "%41b" -> "Ab"; '+' is a space in a query.
std::string percent_decode(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i] == '+' ? ' ' : s[i]);
    }
  }
  return out;
}

// The path of a request target and the value of its `token` query parameter.
void split_resource(const std::string& resource, std::string& path, std::string& token) {
  const size_t q = resource.find('?');
  path = resource.substr(0, q);
  token.clear();
  if (q == std::string::npos) return;
  const std::string query = resource.substr(q + 1);
  size_t start = 0;
  while (start <= query.size()) {
    size_t end = query.find('&', start);
    if (end == std::string::npos) end = query.size();
    const std::string kv = query.substr(start, end - start);
    if (kv.rfind("token=", 0) == 0) token = percent_decode(kv.substr(6));
    start = end + 1;
  }
}

bool is_uint32(const json& j) {
  return j.is_number_unsigned() || (j.is_number_integer() && j.get<int64_t>() >= 0 &&
                                    j.get<int64_t>() <= static_cast<int64_t>(UINT32_MAX));
}

}  // namespace

struct FoxgloveServer::Impl {
  struct Client {
    connection_hdl hdl;
    std::string remote;
    std::map<uint32_t, uint32_t> channel_of;       ///< subscription id -> channel
    std::map<uint32_t, uint32_t> subscription_of;  ///< channel -> subscription id
    bool all_params = false;
    std::set<std::string> params;
    std::deque<std::string> queue;  ///< binary frames waiting for room in the socket buffer
    size_t queue_bytes = 0;
    uint64_t sent = 0, dropped = 0;
    size_t buffered = 0;
  };

  ServerOptions opt;
  std::vector<Channel> channels;              ///< under m
  std::map<uint32_t, size_t> channel_index;  ///< under m
  Callbacks cb;
  FoxgloveServer* owner = nullptr;
  std::string session_id;

  WsServer ws;
  std::unique_ptr<asio::steady_timer> flush_timer;
  std::thread thread;
  std::atomic<bool> stopping{false};

  mutable std::mutex m;  ///< clients and subscriber counts (read by clients(), subscribed())
  std::map<connection_hdl, Client, std::owner_less<connection_hdl>> clients;
  std::map<uint32_t, int> subscribers;  ///< channel -> clients subscribed

  void send_text(connection_hdl h, const json& j) {
    websocketpp::lib::error_code ec;
    ws.send(h, j.dump(), websocketpp::frame::opcode::text, ec);
  }

  // Network thread, under m.
  void push(Client& c, std::string frame) {
    c.queue_bytes += frame.size();
    c.queue.push_back(std::move(frame));
    while (c.queue.size() > 1 &&
           (c.queue.size() > opt.queue_messages || c.queue_bytes > opt.queue_bytes)) {
      c.queue_bytes -= c.queue.front().size();
      c.queue.pop_front();
      ++c.dropped;
      owner->dropped_.fetch_add(1);
    }
    flush(c);
  }

  void flush(Client& c) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = ws.get_con_from_hdl(c.hdl, ec);
    if (ec || !con) return;
    while (!c.queue.empty() && con->get_buffered_amount() < opt.high_water) {
      con->send(c.queue.front(), websocketpp::frame::opcode::binary);
      c.queue_bytes -= c.queue.front().size();
      c.queue.pop_front();
      ++c.sent;
    }
    c.buffered = con->get_buffered_amount();
  }

  void arm_flush_timer() {
    if (stopping.load()) return;
    flush_timer->expires_after(std::chrono::milliseconds(5));
    flush_timer->async_wait([this](const asio::error_code& ec) {
      if (ec || stopping.load()) return;
      {
        std::lock_guard<std::mutex> lock(m);
        for (auto& [h, c] : clients)
          if (!c.queue.empty() || c.buffered) flush(c);
      }
      arm_flush_timer();
    });
  }

  // A subscriber more (+1) or fewer (-1) on `channel`; calls back on the first and the last.
  void count_subscriber(uint32_t channel, int delta, std::vector<std::pair<uint32_t, bool>>& calls) {
    int& n = subscribers[channel];
    n += delta;
    if (delta > 0 && n == 1) calls.push_back({channel, true});
    if (delta < 0 && n == 0) calls.push_back({channel, false});
  }
  void run_calls(const std::vector<std::pair<uint32_t, bool>>& calls) {
    if (!cb.on_subscription) return;
    for (const auto& [ch, on] : calls) cb.on_subscription(ch, on);
  }

  bool token_ok(const std::string& token) const { return opt.token.empty() || token == opt.token; }

  bool on_validate(connection_hdl h) {
    WsServer::connection_ptr con = ws.get_con_from_hdl(h);
    std::string path, token;
    split_resource(con->get_resource(), path, token);
    if (!token_ok(token)) {
      con->set_status(websocketpp::http::status_code::unauthorized);
      spdlog::warn("live view: refused a client from {} without the right token",
                   con->get_remote_endpoint());
      return false;
    }
    const auto& protocols = con->get_requested_subprotocols();
    if (std::find(protocols.begin(), protocols.end(), kSubprotocol) == protocols.end()) {
      con->set_status(websocketpp::http::status_code::bad_request,
                      std::string("this server speaks the ") + kSubprotocol + " subprotocol");
      return false;
    }
    {
      std::lock_guard<std::mutex> lock(m);
      if (clients.size() >= opt.max_clients) {
        con->set_status(websocketpp::http::status_code::service_unavailable);
        return false;
      }
    }
    con->select_subprotocol(kSubprotocol);
    return true;
  }

  void on_open(connection_hdl h) {
    WsServer::connection_ptr con = ws.get_con_from_hdl(h);
    {
      std::lock_guard<std::mutex> lock(m);
      Client& c = clients[h];
      c.hdl = h;
      c.remote = con->get_remote_endpoint();
    }
    std::vector<std::string> caps;
    if (opt.parameters) caps = {"parameters", "parametersSubscribe"};
    caps.insert(caps.end(), opt.capabilities.begin(), opt.capabilities.end());
    send_text(h, server_info(opt.name, caps, session_id, opt.metadata));
    std::vector<Channel> now;
    {
      std::lock_guard<std::mutex> lock(m);
      now = channels;
    }
    send_text(h, advertise(now));
  }

  void on_close(connection_hdl h) {
    std::vector<std::pair<uint32_t, bool>> calls;
    {
      std::lock_guard<std::mutex> lock(m);
      auto it = clients.find(h);
      if (it == clients.end()) return;
      for (const auto& [ch, sub] : it->second.subscription_of) count_subscriber(ch, -1, calls);
      clients.erase(it);
    }
    run_calls(calls);
  }

  void on_http(connection_hdl h) {
    WsServer::connection_ptr con = ws.get_con_from_hdl(h);
    std::string path, token;
    split_resource(con->get_resource(), path, token);
    con->append_header("Cache-Control", "no-store");
    if (con->get_request().get_method() != "GET") {
      con->set_status(websocketpp::http::status_code::method_not_allowed);
      return;
    }
    if (!token_ok(token)) {
      con->set_status(websocketpp::http::status_code::unauthorized);
      con->append_header("Content-Type", "text/plain");
      con->set_body("this tether live view needs its token: open the URL with ?token=...\n");
      return;
    }
    std::string body, type;
    bool found = false;
    try {
      found = cb.http_get && cb.http_get(path, body, type);
    } catch (const std::exception& e) {
      con->set_status(websocketpp::http::status_code::internal_server_error);
      con->set_body(std::string(e.what()) + "\n");
      return;
    }
    if (!found) {
      con->set_status(websocketpp::http::status_code::not_found);
      con->append_header("Content-Type", "text/plain");
      con->set_body("no such page: " + path + "\n");
      return;
    }
    con->set_status(websocketpp::http::status_code::ok);
    con->append_header("Content-Type", type);
    con->set_body(body);
  }

  void on_message(connection_hdl h, WsServer::message_ptr msg) {
    if (msg->get_opcode() != websocketpp::frame::opcode::text) {
      send_text(h, status(2, "this server takes no binary messages (no clientPublish, no services)"));
      return;
    }
    json j;
    try {
      j = json::parse(msg->get_payload());
    } catch (const json::exception& e) {
      send_text(h, status(2, std::string("message is not JSON: ") + e.what()));
      return;
    }
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
      send_text(h, status(2, "message has no \"op\" string"));
      return;
    }
    const std::string op = j["op"].get<std::string>();
    try {
      if (!opt.parameters && op.find("arameter") != std::string::npos)
        send_text(h, status(2, "this server has no parameters (capability 'parameters' not given)"));
      else if (op == "subscribe") subscribe(h, j);
      else if (op == "unsubscribe") unsubscribe(h, j);
      else if (op == "getParameters") get_parameters(h, j);
      else if (op == "setParameters") set_parameters(h, j);
      else if (op == "subscribeParameterUpdates") parameter_updates(h, j, true);
      else if (op == "unsubscribeParameterUpdates") parameter_updates(h, j, false);
      else send_text(h, status(1, "op '" + op + "' is not supported by this server"));
    } catch (const std::exception& e) {
      send_text(h, status(2, "op '" + op + "': " + e.what()));
    }
  }

  void subscribe(connection_hdl h, const json& j) {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array())
      return send_text(h, status(2, "subscribe: \"subscriptions\" must be an array"));
    std::vector<json> problems;
    std::vector<std::pair<uint32_t, bool>> calls;
    {
      std::lock_guard<std::mutex> lock(m);
      auto it = clients.find(h);
      if (it == clients.end()) return;
      Client& c = it->second;
      for (const auto& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !is_uint32(s["id"]) ||
            !is_uint32(s["channelId"])) {
          problems.push_back(status(2, "subscribe: each subscription needs \"id\" and \"channelId\" "
                                       "(unsigned integers)"));
          continue;
        }
        const uint32_t id = s["id"].get<uint32_t>(), ch = s["channelId"].get<uint32_t>();
        if (!channel_index.count(ch)) {
          problems.push_back(status(2, "subscribe: no channel " + std::to_string(ch)));
        } else if (c.channel_of.count(id)) {
          problems.push_back(status(2, "subscribe: subscription id " + std::to_string(id) +
                                           " is in use; unsubscribe it first"));
        } else if (c.subscription_of.count(ch)) {
          problems.push_back(status(1, "subscribe: channel " + std::to_string(ch) +
                                           " is already subscribed by this client"));
        } else {
          c.channel_of[id] = ch;
          c.subscription_of[ch] = id;
          count_subscriber(ch, +1, calls);
        }
      }
    }
    for (const auto& p : problems) send_text(h, p);
    run_calls(calls);
  }

  void unsubscribe(connection_hdl h, const json& j) {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array())
      return send_text(h, status(2, "unsubscribe: \"subscriptionIds\" must be an array"));
    std::vector<std::pair<uint32_t, bool>> calls;
    {
      std::lock_guard<std::mutex> lock(m);
      auto it = clients.find(h);
      if (it == clients.end()) return;
      Client& c = it->second;
      for (const auto& s : j["subscriptionIds"]) {
        if (!is_uint32(s)) continue;
        auto sub = c.channel_of.find(s.get<uint32_t>());
        if (sub == c.channel_of.end()) continue;
        c.subscription_of.erase(sub->second);
        count_subscriber(sub->second, -1, calls);
        c.channel_of.erase(sub);
      }
    }
    run_calls(calls);
  }

  static std::vector<std::string> names_of(const json& j, const char* field) {
    std::vector<std::string> names;
    if (j.contains(field) && j[field].is_array())
      for (const auto& n : j[field])
        if (n.is_string()) names.push_back(n.get<std::string>());
    return names;
  }

  void get_parameters(connection_hdl h, const json& j) {
    json reply = {{"op", "parameterValues"},
                  {"parameters", cb.get_parameters(names_of(j, "parameterNames"))}};
    if (j.contains("id") && j["id"].is_string()) reply["id"] = j["id"];
    send_text(h, reply);
  }

  void set_parameters(connection_hdl h, const json& j) {
    if (!j.contains("parameters") || !j["parameters"].is_array())
      return send_text(h, status(2, "setParameters: \"parameters\" must be an array"));
    json values = json::array();
    const auto errors = cb.set_parameters(j["parameters"], values);
    for (const auto& [name, message] : errors) send_text(h, status(2, message, "param:" + name));
    json reply = {{"op", "parameterValues"}, {"parameters", values}};
    if (j.contains("id") && j["id"].is_string()) reply["id"] = j["id"];
    // The spec answers only requests with an id; errors go out as status messages either way.
    if (reply.contains("id")) send_text(h, reply);
  }

  void parameter_updates(connection_hdl h, const json& j, bool on) {
    const auto names = names_of(j, "parameterNames");
    std::lock_guard<std::mutex> lock(m);
    auto it = clients.find(h);
    if (it == clients.end()) return;
    Client& c = it->second;
    if (names.empty()) {
      c.all_params = on;
      if (!on) c.params.clear();
    }
    for (const auto& n : names) {
      if (on) c.params.insert(n);
      else c.params.erase(n);
    }
  }
};

FoxgloveServer::FoxgloveServer(ServerOptions options, std::vector<Channel> channels,
                               Callbacks callbacks)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.opt = std::move(options);
  s.channels = std::move(channels);
  for (size_t i = 0; i < s.channels.size(); ++i) s.channel_index[s.channels[i].id] = i;
  s.cb = std::move(callbacks);
  s.owner = this;
  s.session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());

  s.ws.clear_access_channels(websocketpp::log::alevel::all);
  s.ws.clear_error_channels(websocketpp::log::elevel::all);
  s.ws.init_asio();
  s.ws.set_reuse_addr(true);
  s.ws.set_max_message_size(1u << 20);  // what a client may send: parameters, subscriptions
  s.ws.set_max_http_body_size(1u << 16);
  s.ws.set_validate_handler([&s](connection_hdl h) { return s.on_validate(h); });
  s.ws.set_open_handler([&s](connection_hdl h) { s.on_open(h); });
  s.ws.set_close_handler([&s](connection_hdl h) { s.on_close(h); });
  s.ws.set_fail_handler([&s](connection_hdl h) { s.on_close(h); });
  s.ws.set_http_handler([&s](connection_hdl h) { s.on_http(h); });
  s.ws.set_message_handler(
      [&s](connection_hdl h, WsServer::message_ptr msg) { s.on_message(h, msg); });

  const std::string where = s.opt.address + ":" + std::to_string(s.opt.port);
  asio::error_code aec;
  const std::string host = s.opt.address == "localhost" ? "127.0.0.1" : s.opt.address;
  const asio::ip::address addr = asio::ip::make_address(host, aec);
  if (aec)
    throw std::runtime_error("live view: '" + s.opt.address +
                             "' is not an IP address to listen on (e.g. 127.0.0.1, 0.0.0.0)");
  websocketpp::lib::error_code ec;
  s.ws.listen(asio::ip::tcp::endpoint(addr, s.opt.port), ec);
  if (!ec) s.ws.start_accept(ec);
  if (ec)
    throw std::runtime_error("live view: cannot listen on " + where + ": " + ec.message() +
                             " (is another program using the port? pick another with "
                             "--live PORT, or 0 for any free one)");
  port_ = s.ws.get_local_endpoint(ec).port();
  s.flush_timer = std::make_unique<asio::steady_timer>(s.ws.get_io_service());
  s.arm_flush_timer();
  s.thread = std::thread([&s] {
    if (s.opt.on_thread_start) s.opt.on_thread_start();
    try {
      s.ws.run();
    } catch (const std::exception& e) {
      spdlog::error("live view: network thread ended: {}", e.what());
    }
  });
}

FoxgloveServer::~FoxgloveServer() {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    std::vector<connection_hdl> open;
    {
      std::lock_guard<std::mutex> lock(s.m);
      for (auto& [h, c] : s.clients) open.push_back(h);
    }
    for (auto& h : open) s.ws.close(h, websocketpp::close::status::going_away, "graph ended", ec);
  });
  // Let the closing handshakes go out, but never wait long for a client that does not answer.
  for (int i = 0; i < 50; ++i) {
    {
      std::lock_guard<std::mutex> lock(s.m);
      if (s.clients.empty()) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  s.stopping = true;
  s.ws.stop();
  if (s.thread.joinable()) s.thread.join();
}

std::string FoxgloveServer::url() const {
  const std::string host = impl_->opt.address == "0.0.0.0" ? "127.0.0.1" : impl_->opt.address;
  std::string u = "http://" + host + ":" + std::to_string(port_) + "/";
  if (!impl_->opt.token.empty()) u += "?token=" + impl_->opt.token;
  return u;
}

void FoxgloveServer::publish(uint32_t channel, uint64_t stamp_ns,
                             std::shared_ptr<const std::string> payload) {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s, channel, stamp_ns, payload] {
    std::lock_guard<std::mutex> lock(s.m);
    for (auto& [h, c] : s.clients) {
      auto sub = c.subscription_of.find(channel);
      if (sub != c.subscription_of.end()) s.push(c, message_data(sub->second, stamp_ns, *payload));
    }
  });
}

void FoxgloveServer::publish_time(uint64_t stamp_ns) {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s, stamp_ns] {
    std::lock_guard<std::mutex> lock(s.m);
    for (auto& [h, c] : s.clients) s.push(c, time_message(stamp_ns));
  });
}

void FoxgloveServer::parameters_changed(const json& parameters) {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s, parameters] {
    std::vector<std::pair<connection_hdl, json>> out;
    {
      std::lock_guard<std::mutex> lock(s.m);
      for (auto& [h, c] : s.clients) {
        json mine = json::array();
        for (const auto& p : parameters)
          if (c.all_params || c.params.count(p.value("name", ""))) mine.push_back(p);
        if (!mine.empty()) out.push_back({h, {{"op", "parameterValues"}, {"parameters", mine}}});
      }
    }
    for (const auto& [h, j] : out) s.send_text(h, j);
  });
}

void FoxgloveServer::add_channel(Channel channel) {
  Impl& s = *impl_;
  std::vector<connection_hdl> open;
  {
    std::lock_guard<std::mutex> lock(s.m);
    s.channel_index[channel.id] = s.channels.size();
    s.channels.push_back(channel);
    for (auto& [h, c] : s.clients) open.push_back(h);
  }
  asio::post(s.ws.get_io_service(), [&s, channel, open] {
    for (const auto& h : open) s.send_text(h, advertise({channel}));
  });
}

bool FoxgloveServer::subscribed(uint32_t channel) const {
  std::lock_guard<std::mutex> lock(impl_->m);
  auto it = impl_->subscribers.find(channel);
  return it != impl_->subscribers.end() && it->second > 0;
}

std::vector<ClientStats> FoxgloveServer::clients() const {
  std::vector<ClientStats> out;
  std::lock_guard<std::mutex> lock(impl_->m);
  for (const auto& [h, c] : impl_->clients)
    out.push_back({c.remote, static_cast<int>(c.subscription_of.size()), c.sent, c.dropped,
                   c.queue.size(), c.buffered});
  return out;
}

}  // namespace tether::live
