#pragma once
// What the server's open connections hold, counted separately so one kind cannot crowd out the
// other: HTTP connections (from accept to close), WebSockets (from the upgrade to their end) in
// all and per Origin. A Slot counts while it lives; an HTTP session that becomes a WebSocket gives
// its HTTP slot back and takes a WebSocket one. Thread-safe.
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace apm::server {

struct ConnectionCaps {
  int http = 64;                // HTTP connections at once
  int websockets = 32;          // WebSocket sessions at once
  int websockets_per_origin = 16;  // of them with the same Origin header ("" for none)
};

class ConnectionSlots {
 public:
  class Slot {
   public:
    Slot(Slot&& other) noexcept;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    Slot& operator=(Slot&&) = delete;
    ~Slot();

   private:
    friend class ConnectionSlots;
    Slot(ConnectionSlots* owner, bool websocket, std::string origin);
    ConnectionSlots* owner_;
    bool websocket_;
    std::string origin_;
  };

  explicit ConnectionSlots(ConnectionCaps caps) : caps_(caps) {}

  // nullopt at the cap, unless `past_cap` (a slow connection is being dropped to make room).
  [[nodiscard]] std::optional<Slot> http(bool past_cap = false);
  // nullopt at either cap; `why` then says which.
  [[nodiscard]] std::optional<Slot> webSocket(const std::string& origin, std::string* why);

  [[nodiscard]] int httpOpen() const;
  [[nodiscard]] int webSocketsOpen() const;
  [[nodiscard]] const ConnectionCaps& caps() const { return caps_; }

 private:
  void release(const Slot& slot);

  ConnectionCaps caps_;
  mutable std::mutex mutex_;
  int http_ = 0;
  int websockets_ = 0;
  std::map<std::string, int> by_origin_;
};

}  // namespace apm::server
