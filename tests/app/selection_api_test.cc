// The selection routes (issue 3, item 3) over real HTTP on 127.0.0.1 against a simulated
// workstation with a store: the round trip, every bad input as 4xx JSON naming the field,
// concurrent strokes superseding each other, the rows recorded in tandem.sqlite, and the model
// fit that follows each answer in the background (event "selection_fit", then GET).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../test_utilities/served_workstation.h"
#include "app/api_routes.h"
#include "app/live_camera_source.h"
#include "app/selection_record.h"
#include "app/workstation.h"
#include "common/image_io.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "store/store.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kTarget[] = "soup_can";  // opaque, in the middle of the default first view
constexpr int kMarginPx = 10;

using Served = ServedWorkstation;

json Post(httplib::Client& c, const std::string& path, const json& body, int want_status) {
  const auto r = c.Post(path, body.dump(), "application/json");
  EXPECT_TRUE(r) << path;
  if (!r) return json();
  EXPECT_EQ(r->status, want_status) << path << " " << r->body;
  return json::parse(r->body);
}

// A 4xx JSON error with `code` (any when empty) and `field` (null when empty).
void ExpectError(const httplib::Result& r, int status, const std::string& code,
                 const std::string& field) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("application/json", 0), 0u);
  const json body = json::parse(r->body);
  ASSERT_TRUE(body.contains("error")) << r->body;
  if (!code.empty()) {
    EXPECT_EQ(body["error"]["code"], code) << r->body;
  }
  if (field.empty()) {
    EXPECT_TRUE(body["error"]["field"].is_null()) << r->body;
  } else {
    EXPECT_EQ(body["error"]["field"], field) << r->body;
  }
  EXPECT_FALSE(body["error"]["message"].get<std::string>().empty());
}

std::vector<uint8_t> Bytes(const std::string& s) { return {s.begin(), s.end()}; }

struct Scene {
  std::string snapshot_id;
  int label = 0;
  ImageU16 labels;
  json rect;  // the target's bounding box plus a margin
};

// Takes a snapshot and finds the target's bounding box in its label image.
Scene TakeSnapshot(httplib::Client& c) {
  Scene s;
  s.snapshot_id = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json state = json::parse(c.Get("/api/v1/state")->body);
  for (const json& o : state["scene"]["objects"]) {
    if (o["name"] == kTarget) s.label = o["label"];
  }
  EXPECT_GT(s.label, 0) << kTarget << " is not in the default scene";
  const auto png = c.Get("/api/v1/snapshots/" + s.snapshot_id + "/labels16.png");
  EXPECT_TRUE(png && png->status == 200);
  s.labels = DecodePng16(Bytes(png->body));
  int x0 = s.labels.width(), y0 = s.labels.height(), x1 = -1, y1 = -1;
  for (int v = 0; v < s.labels.height(); ++v) {
    for (int u = 0; u < s.labels.width(); ++u) {
      if (s.labels.at(u, v) != s.label) continue;
      x0 = std::min(x0, u), x1 = std::max(x1, u), y0 = std::min(y0, v), y1 = std::max(y1, v);
    }
  }
  EXPECT_GT(x1 - x0, 20) << kTarget << " hardly visible";
  s.rect = {{"x", x0 - kMarginPx},
            {"y", y0 - kMarginPx},
            {"width", x1 - x0 + 1 + 2 * kMarginPx},
            {"height", y1 - y0 + 1 + 2 * kMarginPx}};
  return s;
}

std::string SelectionsPath(const Scene& s) {
  return "/api/v1/snapshots/" + s.snapshot_id + "/selections";
}

// A background stroke along the rectangle's top margin, off the object.
json MarginStroke(const json& rect, int row_offset = 3) {
  const double v = rect["y"].get<int>() + row_offset;
  const double u0 = rect["x"].get<int>() + 3, u1 = u0 + rect["width"].get<int>() - 6;
  return {{"label", "bg"}, {"radius_px", 2}, {"points", {{u0, v}, {u1, v}}}};
}

double MaskIou(httplib::Client& c, const json& answer, const Scene& s) {
  const auto png = c.Get(answer["mask_url"].get<std::string>());
  EXPECT_TRUE(png && png->status == 200);
  const Image<uint8_t> mask = DecodePng(Bytes(png->body));
  EXPECT_EQ(mask.width(), s.labels.width());
  EXPECT_EQ(mask.height(), s.labels.height());
  int64_t inter = 0, uni = 0, area = 0;
  for (int v = 0; v < mask.height(); ++v) {
    for (int u = 0; u < mask.width(); ++u) {
      const bool m = mask.at(u, v) > 127, l = s.labels.at(u, v) == s.label;
      inter += m && l;
      uni += m || l;
      area += m;
    }
  }
  EXPECT_EQ(area, answer["area_px"].get<int64_t>()) << "mask.png and area_px disagree";
  return uni ? static_cast<double>(inter) / uni : 0;
}

TEST(SelectionApi, StartStrokeUndoRedoClearModeRoundTrip) {
  Served srv("selection_round_trip");
  auto c = srv.Client();
  const Scene s = TakeSnapshot(c);

  const json start = Post(c, SelectionsPath(s), {{"rect", s.rect}}, 201);
  const std::string id = start["id"];
  EXPECT_EQ(id.rfind("sel-", 0), 0u);
  EXPECT_EQ(start["snapshot_id"], s.snapshot_id);
  EXPECT_EQ(start["revision"], 1);
  EXPECT_EQ(start["operation"], "start");
  EXPECT_EQ(start["rect"], s.rect);
  EXPECT_EQ(start["mode"], "color+range");  // the default when the snapshot has depth
  EXPECT_EQ(start["status"], "ok");
  EXPECT_FALSE(start["can_undo"]);
  EXPECT_TRUE(start["strokes"].empty());
  ASSERT_FALSE(start["outline"].empty());
  EXPECT_FALSE(start["outline"][0]["hole"]);
  EXPECT_GE(start["outline"][0]["points"].size(), 4u);
  EXPECT_GT(start["timing_ms"]["total"].get<double>(), 0);
  EXPECT_TRUE(start.contains("fit"));
  EXPECT_GE(MaskIou(c, start, s), 0.9);

  const std::string base = "/api/v1/selections/" + id;
  const json answer = Post(c, base + "/strokes", MarginStroke(s.rect), 200);
  EXPECT_EQ(answer["revision"], 2);
  EXPECT_EQ(answer["operation"], "stroke");
  EXPECT_EQ(answer["stroke_count"], 1);
  EXPECT_TRUE(answer["can_undo"]);
  EXPECT_FALSE(answer["can_redo"]);
  EXPECT_TRUE(answer["refined"]);
  // The refinement answers after its cut; its model iteration follows as the polish, whose
  // answer (same revision) GET then gives, and mask.png with it.
  EXPECT_TRUE(answer["polishing"]);
  EXPECT_FALSE(answer["polished"]);
  json stroke = json::object();
  for (int i = 0; i < 500 && !stroke.value("polished", false); ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto got = c.Get(base);
    ASSERT_TRUE(got && got->status == 200);
    stroke = json::parse(got->body);
  }
  ASSERT_TRUE(stroke["polished"]) << "no polished answer within 5 s";
  EXPECT_FALSE(stroke["polishing"]);
  EXPECT_EQ(stroke["revision"], 2);
  EXPECT_EQ(stroke["operation"], "stroke");
  EXPECT_GE(MaskIou(c, stroke, s), 0.9);

  const json undo = Post(c, base + "/undo", json::object(), 200);
  EXPECT_EQ(undo["revision"], 3);
  EXPECT_EQ(undo["stroke_count"], 0);
  EXPECT_TRUE(undo["from_history"]);
  EXPECT_TRUE(undo["can_redo"]);
  EXPECT_EQ(undo["area_px"], start["area_px"]);
  EXPECT_EQ(undo["outline"], start["outline"]);

  const json redo = Post(c, base + "/redo", json::object(), 200);
  EXPECT_EQ(redo["revision"], 4);
  EXPECT_EQ(redo["stroke_count"], 1);
  EXPECT_TRUE(redo["from_history"]);
  EXPECT_EQ(redo["area_px"], stroke["area_px"]);
  ExpectError(c.Post(base + "/redo", "{}", "application/json"), 409, "nothing_to_redo", "");

  const json clear = Post(c, base + "/clear", json::object(), 200);
  EXPECT_EQ(clear["revision"], 5);
  EXPECT_EQ(clear["stroke_count"], 0);
  EXPECT_FALSE(clear["can_redo"]);

  const json mode = Post(c, base + "/mode", {{"mode", "color"}}, 200);
  EXPECT_EQ(mode["revision"], 6);
  EXPECT_EQ(mode["mode"], "color");
  EXPECT_GT(mode["area_px"].get<int64_t>(), 0);

  const auto got = c.Get(base);
  ASSERT_TRUE(got);
  ASSERT_EQ(got->status, 200);
  const json now = json::parse(got->body);
  EXPECT_EQ(now["revision"], 6);
  EXPECT_EQ(now["mode"], "color");
  EXPECT_TRUE(now["strokes"].empty());
  const auto mask = c.Get(base + "/mask.png");
  ASSERT_TRUE(mask);
  EXPECT_EQ(mask->get_header_value("Content-Type"), "image/png");

  // Every answer is a row in <data_dir>/tandem.sqlite, in order, the polish of revision 2 among
  // them (recorded by the worker, so its place among the next rows may vary).
  std::vector<SelectionRecord> rows;
  int polishes = 0;
  for (const SelectionRecord& r : SelectionRecorder(srv.dir()).List(id)) {
    if (r.operation != "polish") {
      rows.push_back(r);
      continue;
    }
    ++polishes;
    EXPECT_EQ(r.revision, 2);
    EXPECT_EQ(r.area_px, stroke["area_px"].get<int64_t>());
  }
  EXPECT_EQ(polishes, 1);
  ASSERT_EQ(rows.size(), 6u);
  const char* ops[] = {"start", "stroke", "undo", "redo", "clear", "mode"};
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].revision, static_cast<int>(i) + 1);
    EXPECT_EQ(rows[i].operation, ops[i]);
    EXPECT_EQ(rows[i].snapshot_id, s.snapshot_id);
    EXPECT_EQ(json::parse(rows[i].rect_json), s.rect);
  }
  EXPECT_EQ(rows[1].area_px, answer["area_px"].get<int64_t>());
  EXPECT_EQ(json::parse(rows[1].strokes_json).size(), 1u);
  EXPECT_EQ(rows[5].mode, "color");
  EXPECT_TRUE(json::parse(rows[0].timings_json).contains("flow"));
}

TEST(SelectionApi, BadInputGives4xxJsonNamingTheField) {
  Served srv("selection_bad_input");
  auto c = srv.Client();
  const Scene s = TakeSnapshot(c);
  const std::string start = SelectionsPath(s);
  const auto post = [&](const std::string& path, const json& body) {
    return c.Post(path, body.dump(), "application/json");
  };
  const json rect = s.rect;

  // The rectangle.
  ExpectError(post(start, {{"rect", {{"x", 600}, {"y", 0}, {"width", 100}, {"height", 50}}}}), 400,
              "invalid_field", "rect");
  ExpectError(post(start, {{"rect", {{"x", -5}, {"y", 10}, {"width", 50}, {"height", 50}}}}), 400,
              "invalid_field", "rect");
  ExpectError(post(start, {{"rect", {{"x", 10}, {"y", 10}, {"width", 0}, {"height", 50}}}}), 400,
              "invalid_field", "rect");
  ExpectError(post(start, {{"rect", {{"x", 10}, {"y", 10}, {"width", 50}}}}), 400, "invalid_field",
              "rect.height");
  ExpectError(post(start, {{"rect", {{"x", 10.5}, {"y", 10}, {"width", 50}, {"height", 50}}}}), 400,
              "invalid_field", "rect.x");
  ExpectError(post(start, json::object()), 400, "invalid_field", "rect");
  // A rectangle over the whole image is not refused (issue 13): the frame's border is the
  // background (a session with frame_border_fraction 0 answers 422 no_background,
  // GraphCutSegmenter.WholeImageRectangleHasNoBackgroundWhenTheBorderIsOff).
  const auto whole_only =
      post(start, {{"rect", {{"x", 0}, {"y", 0}, {"width", 640}, {"height", 480}}}});
  ASSERT_TRUE(whole_only);
  EXPECT_EQ(whole_only->status, 201) << whole_only->body;
  // ...and a background stroke there is used as well.
  const json whole = {{"x", 0}, {"y", 0}, {"width", 640}, {"height", 480}};
  const auto fixed = post(start, {{"rect", whole}, {"strokes", {MarginStroke(whole, 2)}}});
  ASSERT_TRUE(fixed);
  EXPECT_EQ(fixed->status, 201) << fixed->body;

  // Mode and strokes given with the start.
  ExpectError(post(start, {{"rect", rect}, {"mode", "depth"}}), 400, "invalid_field", "mode");
  ExpectError(post(start, {{"rect", rect}, {"mode", 3}}), 400, "invalid_field", "mode");
  json outside = MarginStroke(rect);
  outside["points"].push_back({700, 10});
  ExpectError(post(start, {{"rect", rect}, {"strokes", {outside}}}), 400, "invalid_field",
              "strokes[0].points");
  ExpectError(post(start, {{"rect", rect}, {"strokes", "none"}}), 400, "invalid_field", "strokes");

  // Unknown ids.
  ExpectError(post("/api/v1/snapshots/snap-nope/selections", {{"rect", rect}}), 404, "not_found",
              "id");
  ExpectError(post("/api/v1/selections/sel-nope/strokes", MarginStroke(rect)), 404, "not_found",
              "id");
  ExpectError(c.Get("/api/v1/selections/sel-nope"), 404, "not_found", "id");
  ExpectError(c.Get("/api/v1/selections/sel-nope/mask.png"), 404, "not_found", "id");
  ExpectError(post("/api/v1/selections/sel-nope/undo", json::object()), 404, "not_found", "id");
  ExpectError(c.Get("/api/v1/snapshots/snap-nope/labels16.png"), 404, "not_found", "id");

  // Strokes on a real selection.
  const json sel = Post(c, start, {{"rect", rect}}, 201);
  const std::string base = "/api/v1/selections/" + sel["id"].get<std::string>();
  json stroke = MarginStroke(rect);
  stroke["points"][1] = {640, 100};  // x = width is past the last pixel center
  ExpectError(post(base + "/strokes", stroke), 400, "invalid_field", "points");
  stroke = MarginStroke(rect);
  stroke["points"][0] = {10, 10, 3};  // a point of the wrong size
  ExpectError(post(base + "/strokes", stroke), 400, "invalid_field", "points[0]");
  stroke["points"][0] = {10};
  ExpectError(post(base + "/strokes", stroke), 400, "invalid_field", "points[0]");
  stroke = MarginStroke(rect);
  stroke["points"] = json::array();
  ExpectError(post(base + "/strokes", stroke), 400, "invalid_field", "points");
  stroke = MarginStroke(rect);
  stroke["label"] = "object";
  ExpectError(post(base + "/strokes", stroke), 400, "invalid_field", "label");
  stroke = MarginStroke(rect);
  stroke["radius_px"] = -1;
  ExpectError(post(base + "/strokes", stroke), 400, "invalid_field", "radius_px");
  ExpectError(post(base + "/strokes", json::array()), 400, "malformed_json", "body");
  ExpectError(c.Post(base + "/strokes", "{\"label\": ", "application/json"), 400, "malformed_json",
              "body");
  ExpectError(post(base + "/mode", {{"mode", "colour"}}), 400, "invalid_field", "mode");
  ExpectError(post(base + "/mode", json::object()), 400, "invalid_field", "mode");
  ExpectError(post(base + "/undo", json::object()), 409, "nothing_to_undo", "");

  // A 100 MB body is refused before it is read.
  const std::string huge(100u << 20, ' ');
  const auto big = c.Post(base + "/strokes", huge, "application/json");
  ASSERT_TRUE(big) << "no answer to a 100 MB body: " << httplib::to_string(big.error());
  EXPECT_EQ(big->status, 413) << big->body.substr(0, 200);

  // None of it changed the selection or stopped the server.
  const json now = json::parse(c.Get(base)->body);
  EXPECT_EQ(now["revision"], 1);
  EXPECT_TRUE(now["strokes"].empty());
}

TEST(SelectionApi, ConcurrentStrokesSupersedeOrBothAnswer) {
  Served srv("selection_supersede");
  auto c0 = srv.Client();
  const Scene s = TakeSnapshot(c0);
  const json sel = Post(c0, SelectionsPath(s), {{"rect", s.rect}}, 201);
  const std::string path = "/api/v1/selections/" + sel["id"].get<std::string>() + "/strokes";
  constexpr int kRounds = 4;
  int superseded = 0;
  for (int round = 0; round < kRounds; ++round) {
    struct Answer {
      int status = 0;  // 0: no answer
      json body;
    } r[2];
    std::thread t[2];
    for (int k = 0; k < 2; ++k) {
      t[k] = std::thread([&, k] {
        auto c = srv.Client();
        const auto res =
            c.Post(path, MarginStroke(s.rect, 2 + 2 * k + 4 * round).dump(), "application/json");
        if (res) r[k] = {res->status, json::parse(res->body)};
      });
    }
    for (auto& th : t) th.join();
    int ok = 0;
    int newest = 0;
    for (int k = 0; k < 2; ++k) {
      ASSERT_NE(r[k].status, 0) << "no answer to stroke " << k << " of round " << round;
      if (r[k].status == 200) {
        ++ok;
        newest = std::max(newest, r[k].body["revision"].get<int>());
      } else {
        // The older request: 409 "superseded", no field.
        EXPECT_EQ(r[k].status, 409) << r[k].body.dump();
        EXPECT_EQ(r[k].body["error"]["code"], "superseded") << r[k].body.dump();
        EXPECT_TRUE(r[k].body["error"]["field"].is_null()) << r[k].body.dump();
        ++superseded;
      }
    }
    EXPECT_GE(ok, 1) << "both strokes of round " << round << " were superseded";
    // Both changes are in the document either way; the newest answer includes both.
    const json now = json::parse(c0.Get(path.substr(0, path.size() - 8))->body);
    EXPECT_EQ(now["strokes"].size(), static_cast<size_t>(2 * (round + 1)));
    EXPECT_EQ(now["revision"], 1 + 2 * (round + 1));
    EXPECT_EQ(newest, now["revision"].get<int>());
  }
  std::cout << "# superseded " << superseded << " of " << 2 * kRounds << " concurrent strokes\n";
}

// The first fit also builds the scene's object database (grasps cached on disk), so the
// deadline is generous; it bounds a hang, it does not time anything.
constexpr auto kFitDeadline = std::chrono::seconds(240);

// Waits for the "selection_fit" event of selection `id` at `revision`; every selection_fit
// event seen on the way is appended to `seen`. Null when none came before the deadline.
json WaitFitEvent(server::EventSubscription& sub, const std::string& id, int revision,
                  std::vector<json>* seen) {
  const auto deadline = std::chrono::steady_clock::now() + kFitDeadline;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto e = sub.Next(std::chrono::milliseconds(500));
    if (!e || e->name != "selection_fit") continue;
    json data = json::parse(e->data);
    seen->push_back(data);
    if (data["id"] == id && data["revision"] == revision) return data;
  }
  return nullptr;
}

void ExpectFitOfTarget(const json& fit) {
  ASSERT_TRUE(fit.is_object()) << fit.dump();
  EXPECT_EQ(fit["status"], "ok") << fit.dump();
  EXPECT_EQ(fit["model"], kTarget) << fit.dump();
  EXPECT_FALSE(fit["grasps"].empty()) << fit.dump();
  EXPECT_GT(fit["fit_ms"].get<double>(), 0) << fit.dump();
}

TEST(SelectionApi, FitFollowsTheAnswerAndANewerStrokeSupersedesIt) {
  Served srv("selection_fit");
  auto c = srv.Client();
  const Scene s = TakeSnapshot(c);
  const auto sub = srv.events().Subscribe();
  std::vector<json> seen;

  // The answers come back before the fit: pending, and no fit time in them.
  const json start = Post(c, SelectionsPath(s), {{"rect", s.rect}}, 201);
  const std::string id = start["id"];
  EXPECT_EQ(start["fit"], json({{"status", "pending"}}));
  EXPECT_EQ(start["timing_ms"]["fit"], 0);
  const std::string base = "/api/v1/selections/" + id;
  const json stroke = Post(c, base + "/strokes", MarginStroke(s.rect), 200);
  ASSERT_EQ(stroke["revision"], 2);
  EXPECT_EQ(stroke["fit"]["status"], "pending");

  // The fit of revision 2 arrives as an event, and GET then shows it.
  const json event = WaitFitEvent(*sub, id, 2, &seen);
  ASSERT_FALSE(event.is_null()) << "no selection_fit event for revision 2";
  EXPECT_EQ(event["snapshot_id"], s.snapshot_id);
  ExpectFitOfTarget(event["fit"]);
  const json got = json::parse(c.Get(base)->body);
  EXPECT_EQ(got["revision"], 2);
  ExpectFitOfTarget(got["fit"]);
  EXPECT_EQ(got["fit"], event["fit"]);
  EXPECT_EQ(got["timing_ms"]["fit"], got["fit"]["fit_ms"]);

  // Two strokes in a row: the second supersedes the first one's fit (cancelled, or done just
  // before), and its own fit follows; neither is an error.
  const json third = Post(c, base + "/strokes", MarginStroke(s.rect, 5), 200);
  const json fourth = Post(c, base + "/strokes", MarginStroke(s.rect, 7), 200);
  EXPECT_EQ(third["fit"]["status"], "pending");
  EXPECT_EQ(fourth["fit"]["status"], "pending");
  ASSERT_EQ(fourth["revision"], 4);
  const json last = WaitFitEvent(*sub, id, 4, &seen);
  ASSERT_FALSE(last.is_null()) << "no selection_fit event for revision 4";
  ExpectFitOfTarget(last["fit"]);
  for (const json& e : seen) EXPECT_NE(e["fit"]["status"], "error") << e.dump();
  const json now = json::parse(c.Get(base)->body);
  EXPECT_EQ(now["revision"], 4);
  ExpectFitOfTarget(now["fit"]);

  // Undo onto revision 3's document: its fit again when it was cancelled, else the stored one.
  const json undo = Post(c, base + "/undo", json::object(), 200);
  ASSERT_EQ(undo["revision"], 5);
  EXPECT_TRUE(undo["from_history"]);
  if (undo["fit"]["status"] != "pending") {
    ExpectFitOfTarget(undo["fit"]);
  } else {
    const json refit = WaitFitEvent(*sub, id, 5, &seen);
    ASSERT_FALSE(refit.is_null()) << "no selection_fit event for revision 5";
    ExpectFitOfTarget(refit["fit"]);
  }
  // Onto revision 2's document, fitted above: the stored fit, nothing pending.
  const json undo2 = Post(c, base + "/undo", json::object(), 200);
  EXPECT_EQ(undo2["revision"], 6);
  EXPECT_EQ(undo2["fit"], got["fit"]);
  std::cout << "# fit of revision 2 took " << got["fit"]["fit_ms"].get<double>()
            << " ms in the background; the stroke answer " << stroke["timing_ms"]["total"]
            << " ms\n";
}

}  // namespace
}  // namespace tandem::app
