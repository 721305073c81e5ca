// EventHub fan-out and queues, and the SSE handler over a real connection.
#include "server/event_hub.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <future>

#include "server/http_server.h"

namespace tandem::server {
namespace {

using nlohmann::json;
using std::chrono::milliseconds;

TEST(EventHub, DeliversInOrderToEverySubscriber) {
  EventHub hub;
  auto a = hub.Subscribe();
  auto b = hub.Subscribe();
  EXPECT_EQ(hub.Publish("state", {{"n", 1}}), 1);
  EXPECT_EQ(hub.Publish("snapshot", {{"n", 2}}), 2);
  for (const auto& sub : {a, b}) {
    auto first = sub->Next(milliseconds(0));
    auto second = sub->Next(milliseconds(0));
    ASSERT_TRUE(first && second);
    EXPECT_EQ(first->id, 1);
    EXPECT_EQ(first->name, "state");
    EXPECT_EQ(first->data, R"({"n":1})");
    EXPECT_EQ(second->id, 2);
    EXPECT_FALSE(sub->Next(milliseconds(0)));
  }
  EXPECT_EQ(hub.subscriber_count(), 2);
  a.reset();
  EXPECT_EQ(hub.subscriber_count(), 1);
}

TEST(EventHub, FullQueueDropsOldestAndCounts) {
  EventHub hub({.queue_capacity = 3, .history_capacity = 8});
  auto sub = hub.Subscribe();
  for (int i = 1; i <= 5; ++i) hub.Publish("e", {{"i", i}});
  EXPECT_EQ(sub->dropped(), 2);
  EXPECT_EQ(sub->Next(milliseconds(0))->id, 3);
  EXPECT_EQ(sub->Next(milliseconds(0))->id, 4);
  EXPECT_EQ(sub->Next(milliseconds(0))->id, 5);
}

TEST(EventHub, ReplaysHistoryAfterLastEventId) {
  EventHub hub;
  for (int i = 1; i <= 4; ++i) hub.Publish("e", {{"i", i}});
  auto sub = hub.Subscribe(2);
  EXPECT_EQ(sub->Next(milliseconds(0))->id, 3);
  EXPECT_EQ(sub->Next(milliseconds(0))->id, 4);
  EXPECT_FALSE(sub->Next(milliseconds(0)));
}

TEST(EventHub, CloseWakesAWaitingSubscriber) {
  EventHub hub;
  auto sub = hub.Subscribe();
  auto waiting = std::async(std::launch::async, [&] { return sub->Next(milliseconds(60000)); });
  hub.CloseAll();
  EXPECT_FALSE(waiting.get());
  EXPECT_TRUE(sub->closed());
}

TEST(Sse, FormatsEventLines) {
  EXPECT_EQ(FormatSseEvent({7, "state", R"({"a":1})"}), "id: 7\nevent: state\ndata: {\"a\":1}\n\n");
  EXPECT_EQ(FormatSseEvent({0, "hello", "{}"}), "event: hello\ndata: {}\n\n");
}

constexpr char kToken[] = "feedfeedfeedfeedfeedfeedfeedfeed";

// Reads an SSE stream on a background thread, collecting complete events ("\n\n"-ended).
class SseReader {
 public:
  SseReader(int port, int want_events) : want_(want_events) {
    done_ = std::async(std::launch::async, [this, port] {
      httplib::Client cli("127.0.0.1", port);
      cli.set_read_timeout(10, 0);
      auto res = cli.Get("/api/v1/events", {{"X-Tandem-Token", kToken}},
                         [this](const char* data, size_t n) { return OnData(data, n); });
      return res ? res->status : -1;
    });
  }
  std::future<void> hello() { return hello_.get_future(); }
  int Finish() { return done_.get(); }
  std::vector<std::string> events() {
    std::lock_guard lock(mutex_);
    return events_;
  }

 private:
  bool OnData(const char* data, size_t n) {
    std::lock_guard lock(mutex_);
    buffer_.append(data, n);
    for (size_t end; (end = buffer_.find("\n\n")) != std::string::npos;) {
      events_.push_back(buffer_.substr(0, end + 2));
      buffer_.erase(0, end + 2);
      if (events_.back().find("event: hello") != std::string::npos) hello_.set_value();
    }
    return static_cast<int>(events_.size()) < want_;
  }

  const int want_;
  std::mutex mutex_;
  std::string buffer_;
  std::vector<std::string> events_;
  std::promise<void> hello_;
  std::future<int> done_;
};

ServerParams SseParams() {
  ServerParams p;
  p.token = kToken;
  return p;
}

HelloFunction Hello() {
  return [](const Request& r) {
    return std::make_optional(
        std::make_pair(std::string("hello"), json{{"session", r.session_id.value_or("")}}));
  };
}

TEST(Sse, StreamsPublishedEventsInOrder) {
  EventHub hub;
  HttpServer server(SseParams());
  server.Handle(Method::kGet, "/api/v1/events", EventStreamHandler(hub, {}, Hello()));
  const int port = server.Start();
  // retry hint + hello + 3 events.
  SseReader reader(port, 5);
  reader.hello().wait();
  for (int i = 1; i <= 3; ++i) hub.Publish("state", {{"i", i}});
  reader.Finish();
  const auto events = reader.events();
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0], "retry: 2000\n\n");
  EXPECT_EQ(events[1], "event: hello\ndata: {\"session\":\"\"}\n\n");
  for (int i = 1; i <= 3; ++i) {
    EXPECT_EQ(events[i + 1], "id: " + std::to_string(i) +
                                 "\nevent: state\ndata: {\"i\":" + std::to_string(i) + "}\n\n");
  }
}

TEST(Sse, StopWithOpenStreamsReturnsPromptly) {
  EventHub hub;
  ServerParams p = SseParams();
  HttpServer server(p);
  server.Handle(Method::kGet, "/api/v1/events", EventStreamHandler(hub, {}, Hello()));
  const int port = server.Start();
  std::vector<std::unique_ptr<SseReader>> readers;
  for (int i = 0; i < 3; ++i) readers.push_back(std::make_unique<SseReader>(port, 1000));
  for (auto& r : readers) r->hello().wait();
  EXPECT_EQ(server.active_streams(), 3);
  const auto start = std::chrono::steady_clock::now();
  server.Stop();
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // A liveness bound, not a benchmark: streams see stopping() within ~100 ms, and idle
  // keep-alive waits are bounded by keep_alive_timeout (2 s).
  EXPECT_LT(stop_s, p.keep_alive_timeout.count() + 1.0);
  for (auto& r : readers) r->Finish();
  EXPECT_EQ(server.active_streams(), 0);
}

TEST(Sse, StreamsBeyondTheCapGet503) {
  EventHub hub;
  ServerParams p = SseParams();
  p.max_streams = 1;
  p.threads = 4;
  HttpServer server(p);
  server.Handle(Method::kGet, "/api/v1/events", EventStreamHandler(hub, {}, Hello()));
  const int port = server.Start();
  SseReader first(port, 1000);
  first.hello().wait();
  httplib::Client cli("127.0.0.1", port);
  auto res = cli.Get("/api/v1/events", {{"X-Tandem-Token", kToken}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_EQ(json::parse(res->body)["error"]["code"], "too_many_streams");
  server.Stop();
  first.Finish();
}

}  // namespace
}  // namespace tandem::server
