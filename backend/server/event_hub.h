#pragma once
/**
 * @file Server-sent events: a hub that fans published events out to subscribers, and a
 * handler that streams one subscription as text/event-stream.
 */

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/http_types.h"

namespace tandem::server {

/** One published event. `id` increases by one per Publish(), starting at 1. */
struct Event {
  int64_t id = 0;
  std::string name;
  /** The data, serialised JSON on one line. */
  std::string data;
};

/** Parameters of EventHub. */
struct EventHubParams {
  /** Events queued per subscriber before the oldest is dropped. */
  size_t queue_capacity = 256;
  /** Recent events kept to replay to a client that reconnects with Last-Event-ID. */
  size_t history_capacity = 64;
};

class EventHub;

/**
 * A subscriber's bounded queue. Thread-safe: the hub pushes from publishers' threads, the
 * stream reads on its connection's thread.
 */
class EventSubscription {
 public:
  /** Waits up to `timeout` for the next event; nullopt on timeout or once closed. */
  std::optional<Event> Next(std::chrono::milliseconds timeout);
  /** Events dropped so far because the queue was full (the oldest go first). */
  int64_t dropped() const;
  bool closed() const;
  /** Wakes a waiting Next() and makes further Next() return nullopt. */
  void Close();

 private:
  friend class EventHub;
  explicit EventSubscription(size_t capacity) : capacity_(capacity) {}
  void Push(const Event& event);

  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Event> queue_;
  int64_t dropped_ = 0;
  bool closed_ = false;
};

/**
 * Fans events out to every live subscription. Publish never blocks on a slow client: each
 * subscriber has its own bounded queue. Thread-safe.
 */
class EventHub {
 public:
  explicit EventHub(EventHubParams params = {});

  /** Publishes `data` as event `name` to every subscriber; returns its id. */
  int64_t Publish(std::string_view name, const nlohmann::json& data);
  /**
   * A new subscription. With `last_event_id`, events after it that are still in the history
   * are queued first (for EventSource reconnects).
   */
  std::shared_ptr<EventSubscription> Subscribe(std::optional<int64_t> last_event_id = {});
  /** Subscriptions still open. */
  int subscriber_count() const;
  /** Closes every subscription (their streams end). */
  void CloseAll();

 private:
  const EventHubParams params_;
  mutable std::mutex mutex_;
  int64_t next_id_ = 1;
  std::deque<Event> history_;
  std::vector<std::weak_ptr<EventSubscription>> subscribers_;
};

/** Parameters of the SSE handler. */
struct EventStreamParams {
  /** A comment line is sent after this long without events (keeps proxies and the
   * client's connection check alive). */
  std::chrono::milliseconds heartbeat{10000};
  /** The `retry:` hint: how long EventSource waits before reconnecting. */
  std::chrono::milliseconds retry{2000};
};

/**
 * Called once per connection for a first event, e.g. "hello" {server, session}; return
 * nullopt to send none. The pair is (event name, data).
 */
using HelloFunction =
    std::function<std::optional<std::pair<std::string, nlohmann::json>>(const Request&)>;

/**
 * A handler streaming `hub` as text/event-stream: a `retry:` line, the optional hello event,
 * then each event as `id:`/`event:`/`data:` lines. When the subscriber's queue overflowed, an
 * event "dropped" {"count": total dropped} precedes the next delivered one. Honours the
 * Last-Event-ID header. `hub` must outlive the server.
 */
Handler EventStreamHandler(EventHub& hub, EventStreamParams params = {}, HelloFunction hello = {});

/** One event in wire form: "id: 1\nevent: name\ndata: {...}\n\n" (id omitted when <= 0). */
std::string FormatSseEvent(const Event& event);

}  // namespace tandem::server
