// FoxgloveServer: a WebSocket server speaking the Foxglove protocol (websocketpp on standalone
// Asio, one network thread), plus plain HTTP GETs on the same port for the built-in page. It
// knows channels, subscriptions, clients and their send queues; what the channels carry and
// what parameters mean is its owner's (LiveView), reached through Callbacks.
//
// A client that reads slowly or not at all never slows whoever publishes: every client has a
// bounded queue of message frames that drops its oldest when full (counted per client), and
// frames leave it only while the socket's own buffer is under a high-water mark.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "foxglove_protocol.hpp"

namespace tether::live {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< where to listen: localhost unless asked otherwise
  uint16_t port = 8765;               ///< 0: any free port (port() says which)
  std::string token;                  ///< when set, clients must pass ?token=... in the URL
  std::string name = "tether";        ///< serverInfo name
  nlohmann::json metadata = nlohmann::json::object();
  std::vector<std::string> capabilities;  ///< beyond parameters, parametersSubscribe
  size_t queue_messages = 32;        ///< per client: frames waiting to be sent
  size_t queue_bytes = 8u << 20;     ///< per client: their bytes
  size_t high_water = 1u << 20;      ///< socket buffer beyond which frames wait in the queue
  size_t max_clients = 64;
  bool parameters = true;  ///< capabilities parameters and parametersSubscribe
  std::function<void()> on_thread_start;  ///< run first on the network thread (its priority)
};

/// One connected client, for statistics.
struct ClientStats {
  std::string remote;
  int subscriptions = 0;
  uint64_t sent = 0, dropped = 0;  ///< message frames
  size_t queued = 0;               ///< frames waiting
  size_t buffered = 0;             ///< bytes in the socket's buffer
};

class FoxgloveServer {
 public:
  struct Callbacks {
    /// A channel got its first subscriber (true) or lost its last (false); network thread.
    std::function<void(uint32_t channel, bool subscribed)> on_subscription;
    /// Parameter objects ({"name", "value", "type"}) for `names` (all when empty).
    std::function<nlohmann::json(const std::vector<std::string>& names)> get_parameters;
    /// Sets each of `parameters` ([{"name", "value"}]); returns the error of each refused one
    /// as {name, message}, and fills `values` with the parameters as they now stand.
    std::function<std::vector<std::pair<std::string, std::string>>(
        const nlohmann::json& parameters, nlohmann::json& values)>
        set_parameters;
    /// HTTP GET of `path` (without the query): false for 404.
    std::function<bool(const std::string& path, std::string& body, std::string& content_type)>
        http_get;
  };

  /// Listens at once; throws std::runtime_error naming the address when it cannot.
  FoxgloveServer(ServerOptions options, std::vector<Channel> channels, Callbacks callbacks);
  /// Closes every connection and joins the network thread.
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  uint16_t port() const { return port_; }
  /// "http://ADDRESS:PORT/" (with ?token=... when there is one).
  std::string url() const;

  /// Sends `payload` (encoded once) to every client subscribed to `channel`; any thread.
  void publish(uint32_t channel, uint64_t stamp_ns, std::shared_ptr<const std::string> payload);
  /// A Time message to every client; any thread.
  void publish_time(uint64_t stamp_ns);
  /// parameterValues to the clients subscribed to these parameters; any thread.
  void parameters_changed(const nlohmann::json& parameters);
  /// Adds a channel (its id unused so far) and advertises it to every client; any thread.
  void add_channel(Channel channel);
  /// True when some client subscribes to `channel`.
  bool subscribed(uint32_t channel) const;

  std::vector<ClientStats> clients() const;
  uint64_t dropped() const { return dropped_.load(); }  ///< all clients, all time

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint16_t port_ = 0;
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace tether::live
