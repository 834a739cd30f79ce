#include "live/live_server.hpp"

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>
#include <thread>
#include <vector>

#include "live/decimator.hpp"
#include "live/protocol.hpp"

namespace teleop::live {
namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;

struct Client {
  std::map<std::uint32_t, std::uint16_t> subscriptions;  // subscription id -> channel id
  std::size_t errors = 0;
  Clock::time_point window_start = Clock::now();
  std::size_t window_messages = 0;
  bool closing = false;
};

void bump(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

void validate(const LiveConfig& c) {
  if (!(c.rate_hz > 0.0 && c.rate_hz <= 1000.0) || !std::isfinite(c.rate_hz)) {
    throw std::invalid_argument("live view: 'rate_hz' = " + std::to_string(c.rate_hz) +
                                " must be in (0, 1000]");
  }
  if (c.max_clients == 0) throw std::invalid_argument("live view: 'max_clients' must be > 0");
}

}  // namespace

struct LiveServer::Impl {
  LiveConfig config;
  std::string name;
  asio::io_context io;
  Server server;
  std::thread thread;
  std::uint16_t port = 0;

  // Network thread only.
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  std::vector<log::SinkChannel> channels;
  struct Sample {
    std::int64_t t_ns;
    std::vector<std::uint8_t> data;
  };
  std::map<std::uint16_t, std::deque<Sample>> latched_samples;  // the last kMaxLatched of each

  // Writer thread only.
  Decimator decimator{50.0};
  std::array<bool, kMaxChannels> latched{};

  // Shared: written by the network thread, read by the writer thread.
  std::array<std::atomic<std::uint32_t>, kMaxChannels> subscribers{};
  std::atomic<std::size_t> queued{0};
  struct {
    std::atomic<std::uint64_t> accepted{0}, refused{0}, dropped_slow{0}, dropped_misbehaving{0},
        protocol_errors{0}, messages_sent{0}, queue_drops{0}, clients{0};
  } counters;

  void listen();
  void send_text(Handle h, const std::string& text);
  void drop(Handle h, Client& c, websocketpp::close::status::value code, const std::string& why,
            std::atomic<std::uint64_t>& counter);
  void protocol_error(Handle h, Client& c, const std::string& why);
  bool flooding(Client& c);
  void subscribe(Handle h, Client& c, const protocol::ClientMessage& m);
  void unsubscribe(Handle h, Client& c, const protocol::ClientMessage& m);
  void forget(Client& c);
  void on_text(Handle h, const std::string& text);
  void deliver(std::uint16_t channel, std::int64_t t_ns, const std::vector<std::uint8_t>& data);
  bool send_to(Handle h, Client& c, std::uint32_t subscription, std::int64_t t_ns, const std::vector<std::uint8_t>& data);
  void latch(std::uint16_t channel, std::int64_t t_ns, const std::vector<std::uint8_t>& data);
  bool known_channel(std::uint32_t id) const {
    for (const auto& c : channels) if (c.id == id) return true;
    return false;
  }
};

void LiveServer::Impl::listen() {
  server.clear_access_channels(websocketpp::log::alevel::all);
  server.clear_error_channels(websocketpp::log::elevel::all);
  server.init_asio(&io);
  server.set_reuse_addr(true);
  server.set_max_message_size(kMaxClientMessageBytes);
  server.set_validate_handler([this](Handle h) {
    auto con = server.get_con_from_hdl(h);
    bool offered = false;
    for (const auto& p : con->get_requested_subprotocols()) offered |= p == protocol::kSubprotocol;
    if (!offered || clients.size() >= config.max_clients) {
      bump(counters.refused);
      con->set_status(offered ? websocketpp::http::status_code::service_unavailable
                              : websocketpp::http::status_code::bad_request);
      return false;
    }
    con->select_subprotocol(std::string(protocol::kSubprotocol));
    return true;
  });
  server.set_open_handler([this](Handle h) {
    clients.emplace(h, Client{});
    bump(counters.accepted);
    counters.clients.store(clients.size());
    send_text(h, protocol::server_info(name, std::to_string(Clock::now().time_since_epoch().count())));
    if (!channels.empty()) send_text(h, protocol::advertise(channels));
  });
  auto gone = [this](Handle h) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    forget(it->second);
    clients.erase(it);
    counters.clients.store(clients.size());
  };
  server.set_close_handler(gone);
  server.set_fail_handler(gone);
  server.set_message_handler([this](Handle h, Server::message_ptr msg) {
    if (msg->get_opcode() == websocketpp::frame::opcode::text) {
      on_text(h, msg->get_payload());
      return;
    }
    const auto it = clients.find(h);
    if (it != clients.end() && !flooding(it->second)) {
      protocol_error(h, it->second, "binary client messages are not supported (no clientPublish)");
    }
  });

  const std::string where = config.bind + ":" + std::to_string(config.port);
  asio::error_code aec;
  const auto address = asio::ip::make_address(config.bind, aec);
  if (aec) throw std::invalid_argument("live view: 'bind' = '" + config.bind + "' is not an IP address");
  websocketpp::lib::error_code ec;
  server.listen(asio::ip::tcp::endpoint(address, config.port), ec);
  if (ec) throw std::runtime_error("live view: cannot listen on " + where + ": " + ec.message());
  server.start_accept(ec);
  if (ec) throw std::runtime_error("live view: cannot accept on " + where + ": " + ec.message());
  port = server.get_local_endpoint(aec).port();
}

void LiveServer::Impl::send_text(Handle h, const std::string& text) {
  websocketpp::lib::error_code ec;
  server.send(h, text, websocketpp::frame::opcode::text, ec);
}

void LiveServer::Impl::drop(Handle h, Client& c, websocketpp::close::status::value code,
                            const std::string& why, std::atomic<std::uint64_t>& counter) {
  if (c.closing) return;
  c.closing = true;
  forget(c);
  bump(counter);
  websocketpp::lib::error_code ec;
  server.close(h, code, why, ec);
}

void LiveServer::Impl::protocol_error(Handle h, Client& c, const std::string& why) {
  bump(counters.protocol_errors);
  send_text(h, protocol::status(protocol::StatusLevel::kError, why));
  if (++c.errors >= config.max_client_errors) {
    drop(h, c, websocketpp::close::status::policy_violation, "too many protocol errors",
         counters.dropped_misbehaving);
  }
}

// Counts the message in a one-second window; true (and the client is being dropped) if the
// window is over the limit.
bool LiveServer::Impl::flooding(Client& c) {
  const auto now = Clock::now();
  if (now - c.window_start >= std::chrono::seconds(1)) {
    c.window_start = now;
    c.window_messages = 0;
  }
  return ++c.window_messages > config.max_client_messages_per_s || c.closing;
}

void LiveServer::Impl::subscribe(Handle h, Client& c, const protocol::ClientMessage& m) {
  for (const auto& [id, channel] : m.subscriptions) {
    if (!known_channel(channel)) {
      protocol_error(h, c, "subscribe: unknown channel id " + std::to_string(channel));
    } else if (c.subscriptions.count(id)) {
      protocol_error(h, c, "subscribe: subscription id " + std::to_string(id) + " already in use");
    } else {
      c.subscriptions.emplace(id, static_cast<std::uint16_t>(channel));
      subscribers[channel].fetch_add(1, std::memory_order_relaxed);
      if (const auto it = latched_samples.find(static_cast<std::uint16_t>(channel)); it != latched_samples.end())
        for (const Sample& s : it->second)
          if (!send_to(h, c, id, s.t_ns, s.data)) break;
    }
    if (c.closing) return;
  }
}

void LiveServer::Impl::unsubscribe(Handle h, Client& c, const protocol::ClientMessage& m) {
  for (const auto id : m.unsubscribe_ids) {
    const auto it = c.subscriptions.find(id);
    if (it == c.subscriptions.end()) {
      protocol_error(h, c, "unsubscribe: unknown subscription id " + std::to_string(id));
      if (c.closing) return;
      continue;
    }
    subscribers[it->second].fetch_sub(1, std::memory_order_relaxed);
    c.subscriptions.erase(it);
  }
}

void LiveServer::Impl::forget(Client& c) {
  for (const auto& [id, channel] : c.subscriptions) {
    subscribers[channel].fetch_sub(1, std::memory_order_relaxed);
  }
  c.subscriptions.clear();
}

void LiveServer::Impl::on_text(Handle h, const std::string& text) {
  const auto it = clients.find(h);
  if (it == clients.end()) return;
  Client& c = it->second;
  if (flooding(c)) {
    drop(h, c, websocketpp::close::status::policy_violation,
         "more than " + std::to_string(config.max_client_messages_per_s) + " messages per second",
         counters.dropped_misbehaving);
    return;
  }
  const auto m = protocol::parse_client_message(text);
  switch (m.kind) {
    case protocol::ClientMessage::Kind::kSubscribe: subscribe(h, c, m); break;
    case protocol::ClientMessage::Kind::kUnsubscribe: unsubscribe(h, c, m); break;
    case protocol::ClientMessage::Kind::kError: protocol_error(h, c, m.error); break;
  }
}

// One sample to one subscription of a client; false if the client is gone or was dropped.
bool LiveServer::Impl::send_to(Handle h, Client& c, std::uint32_t subscription, std::int64_t t_ns,
                               const std::vector<std::uint8_t>& data) {
  websocketpp::lib::error_code ec;
  auto con = server.get_con_from_hdl(h, ec);
  if (ec || c.closing) return false;
  if (con->get_buffered_amount() > config.max_client_backlog_bytes) {
    drop(h, c, websocketpp::close::status::try_again_later, "client too slow", counters.dropped_slow);
    return false;
  }
  const auto frame = protocol::message_data(subscription, static_cast<std::uint64_t>(t_ns), data.data(), data.size());
  con->send(frame.data(), frame.size(), websocketpp::frame::opcode::binary);
  bump(counters.messages_sent);
  return true;
}

void LiveServer::Impl::deliver(std::uint16_t channel, std::int64_t t_ns,
                               const std::vector<std::uint8_t>& data) {
  for (auto& [h, c] : clients) {
    for (const auto& [id, ch] : c.subscriptions) {
      if (ch != channel || c.closing) continue;
      if (!send_to(h, c, id, t_ns, data)) break;
    }
  }
}

void LiveServer::Impl::latch(std::uint16_t channel, std::int64_t t_ns, const std::vector<std::uint8_t>& data) {
  std::deque<Sample>& kept = latched_samples[channel];
  kept.push_back({t_ns, data});
  if (kept.size() > kMaxLatched) kept.pop_front();
}

LiveServer::LiveServer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

std::unique_ptr<LiveServer> LiveServer::start(const LiveConfig& config, const std::string& name) {
  validate(config);
  auto impl = std::make_unique<Impl>();
  impl->config = config;
  impl->name = name;
  impl->decimator = Decimator(config.rate_hz);
  impl->listen();
  Impl* raw = impl.get();
  impl->thread = std::thread([raw] { raw->io.run(); });
  return std::unique_ptr<LiveServer>(new LiveServer(std::move(impl)));
}

LiveServer::~LiveServer() {
  Impl* impl = impl_.get();
  asio::post(impl->io, [impl] {
    websocketpp::lib::error_code ec;
    impl->server.stop_listening(ec);
    for (auto& [h, c] : impl->clients) {
      impl->server.close(h, websocketpp::close::status::going_away, "server stopping", ec);
    }
  });
  // Give the clients up to a second to acknowledge the close, so they see 1001 rather than
  // a dropped connection; then stop whatever is left.
  for (int waited_ms = 0; waited_ms < 1000 && impl->counters.clients.load() > 0; waited_ms += 10) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  impl->io.stop();
  if (impl->thread.joinable()) impl->thread.join();
}

std::uint16_t LiveServer::port() const { return impl_->port; }

LiveStats LiveServer::stats() const {
  const auto& c = impl_->counters;
  auto get = [](const std::atomic<std::uint64_t>& a) { return a.load(std::memory_order_relaxed); };
  return {get(c.clients), get(c.accepted), get(c.refused), get(c.dropped_slow),
          get(c.dropped_misbehaving), get(c.protocol_errors), get(c.messages_sent), get(c.queue_drops)};
}

void LiveServer::on_channel(const log::SinkChannel& channel) {
  if (channel.id >= kMaxChannels) return;
  Impl* impl = impl_.get();
  impl->latched[channel.id] = channel.latched();
  asio::post(impl->io, [impl, channel] {
    impl->channels.push_back(channel);
    const std::string text = protocol::advertise({channel});
    for (auto& [h, c] : impl->clients) impl->send_text(h, text);
  });
}

void LiveServer::on_message(std::uint16_t channel_id, std::int64_t log_time_ns,
                            const std::uint8_t* data, std::size_t size) {
  Impl* impl = impl_.get();
  if (channel_id >= kMaxChannels) return;
  if (impl->latched[channel_id]) {  // rare: kept for later subscribers, never decimated or dropped
    asio::post(impl->io, [impl, channel_id, log_time_ns, bytes = std::vector<std::uint8_t>(data, data + size)] {
      impl->latch(channel_id, log_time_ns, bytes);
      impl->deliver(channel_id, log_time_ns, bytes);
    });
    return;
  }
  if (impl->subscribers[channel_id].load(std::memory_order_relaxed) == 0 ||
      !impl->decimator.admit(channel_id, log_time_ns)) {
    return;
  }
  if (impl->queued.load(std::memory_order_relaxed) >= kMaxQueued) {
    bump(impl->counters.queue_drops);
    return;
  }
  impl->queued.fetch_add(1, std::memory_order_relaxed);
  asio::post(impl->io, [impl, channel_id, log_time_ns, bytes = std::vector<std::uint8_t>(data, data + size)] {
    impl->queued.fetch_sub(1, std::memory_order_relaxed);
    impl->deliver(channel_id, log_time_ns, bytes);
  });
}

}  // namespace teleop::live
