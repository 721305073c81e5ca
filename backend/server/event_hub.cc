#include "server/event_hub.h"

#include <algorithm>
#include <stdexcept>

namespace tandem::server {

// --- EventSubscription -------------------------------------------------------------------

std::optional<Event> EventSubscription::Next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || !queue_.empty(); });
  if (closed_ || queue_.empty()) return std::nullopt;
  Event event = std::move(queue_.front());
  queue_.pop_front();
  return event;
}

int64_t EventSubscription::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

bool EventSubscription::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

void EventSubscription::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

void EventSubscription::Push(const Event& event) {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    // A slow client loses the oldest events, never blocks the publisher; the stream tells
    // it how many it missed so it can refetch state.
    while (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(event);
  }
  cv_.notify_one();
}

// --- EventHub ----------------------------------------------------------------------------

EventHub::EventHub(EventHubParams params) : params_(params) {
  if (params_.queue_capacity == 0) {
    throw std::invalid_argument("EventHubParams.queue_capacity must be >= 1, got 0");
  }
}

int64_t EventHub::Publish(std::string_view name, const nlohmann::json& data) {
  std::vector<std::shared_ptr<EventSubscription>> live;
  Event event;
  {
    std::lock_guard lock(mutex_);
    event = Event{next_id_++, std::string(name),
                  data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)};
    history_.push_back(event);
    while (history_.size() > params_.history_capacity) history_.pop_front();
    std::erase_if(subscribers_, [](const auto& weak) { return weak.expired(); });
    for (const auto& weak : subscribers_) {
      if (auto sub = weak.lock()) live.push_back(std::move(sub));
    }
    // Push under the hub lock so that every subscriber sees events in id order.
    for (const auto& sub : live) sub->Push(event);
  }
  return event.id;
}

std::shared_ptr<EventSubscription> EventHub::Subscribe(std::optional<int64_t> last_event_id) {
  std::shared_ptr<EventSubscription> sub(new EventSubscription(params_.queue_capacity));
  std::lock_guard lock(mutex_);
  if (last_event_id) {
    for (const Event& event : history_) {
      if (event.id > *last_event_id) sub->Push(event);
    }
  }
  subscribers_.push_back(sub);
  return sub;
}

int EventHub::subscriber_count() const {
  std::lock_guard lock(mutex_);
  int n = 0;
  for (const auto& weak : subscribers_) {
    if (auto sub = weak.lock(); sub && !sub->closed()) ++n;
  }
  return n;
}

void EventHub::CloseAll() {
  std::lock_guard lock(mutex_);
  for (const auto& weak : subscribers_) {
    if (auto sub = weak.lock()) sub->Close();
  }
}

// --- SSE handler -------------------------------------------------------------------------

std::string FormatSseEvent(const Event& event) {
  std::string out;
  if (event.id > 0) out += "id: " + std::to_string(event.id) + "\n";
  out += "event: " + event.name + "\n";
  // JSON from dump() has no raw newlines, so one data line suffices.
  out += "data: " + event.data + "\n\n";
  return out;
}

namespace {

std::optional<int64_t> ParseLastEventId(const Request& request) {
  auto value = request.Header("last-event-id");
  if (!value || value->empty()) return std::nullopt;
  try {
    return std::stoll(*value);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// State of one open SSE stream; lives as long as the producer closure.
struct SseStream {
  std::shared_ptr<EventSubscription> sub;
  EventStreamParams params;
  std::string preamble;  // retry hint + hello, sent on the first call
  int64_t reported_dropped = 0;
  std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();

  ~SseStream() { sub->Close(); }

  bool Produce(StreamContext& context) {
    using namespace std::chrono;
    if (!preamble.empty()) {
      if (!context.Write(preamble)) return false;
      preamble.clear();
      last_write = steady_clock::now();
    }
    if (context.stopping() || sub->closed()) return false;
    // Wait in short slices so Stop() is seen within ~100 ms.
    auto event = sub->Next(milliseconds(100));
    std::string out;
    if (event) {
      const int64_t dropped = sub->dropped();
      if (dropped != reported_dropped) {
        reported_dropped = dropped;
        out += FormatSseEvent({0, "dropped", nlohmann::json{{"count", dropped}}.dump()});
      }
      out += FormatSseEvent(*event);
    } else if (steady_clock::now() - last_write >= params.heartbeat) {
      out = ": heartbeat\n\n";
    } else {
      return true;
    }
    last_write = steady_clock::now();
    return context.Write(out);
  }
};

}  // namespace

Handler EventStreamHandler(EventHub& hub, EventStreamParams params, HelloFunction hello) {
  return [&hub, params, hello](const Request& request) {
    auto stream = std::make_shared<SseStream>();
    stream->sub = hub.Subscribe(ParseLastEventId(request));
    stream->params = params;
    stream->preamble = "retry: " + std::to_string(params.retry.count()) + "\n\n";
    if (hello) {
      if (auto first = hello(request)) {
        stream->preamble += FormatSseEvent(
            {0, first->first,
             first->second.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)});
      }
    }
    Response response;
    response.content_type = "text/event-stream";
    response.headers["Cache-Control"] = "no-cache, no-store";
    response.headers["X-Accel-Buffering"] = "no";
    response.stream = [stream](StreamContext& context) { return stream->Produce(context); };
    return response;
  };
}

}  // namespace tandem::server
