// The facet routes (issue 5, items 5 and 6) over real HTTP against the simulated rubble scene
// (fixed-base arm, gravel-topped table, a pile of natural objects, a bin): facets of a
// snapshot with their images, actions and objects; a grasp on a facet and an "act here" push
// run as compliant jobs to the end; the 3D view draws a facet's axes; a one-action clearing
// run; every bad request a 4xx naming the field.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>

#include "../test_utilities/served_workstation.h"
#include "common/image_io.h"

namespace tandem::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

json Post(httplib::Client& c, const std::string& path, const json& body, int want_status) {
  const auto r = c.Post(path, body.dump(), "application/json");
  EXPECT_TRUE(r) << path;
  if (!r) return json();
  EXPECT_EQ(r->status, want_status) << path << " " << body.dump() << " -> " << r->body;
  return json::parse(r->body);
}

json Get(httplib::Client& c, const std::string& path) {
  const auto r = c.Get(path);
  EXPECT_TRUE(r && r->status == 200) << path;
  return r ? json::parse(r->body) : json();
}

void ExpectError(httplib::Client& c, const std::string& path, const json& body, int status,
                 const std::string& field) {
  const auto r = c.Post(path, body.dump(), "application/json");
  ASSERT_TRUE(r) << path;
  EXPECT_EQ(r->status, status) << body.dump() << " -> " << r->body;
  const json e = json::parse(r->body);
  ASSERT_TRUE(e.contains("error")) << r->body;
  if (field.empty()) {
    EXPECT_TRUE(e["error"]["field"].is_null()) << r->body;
  } else {
    EXPECT_EQ(e["error"]["field"], field) << body.dump() << " -> " << r->body;
  }
  EXPECT_FALSE(e["error"]["message"].get<std::string>().empty());
}

json WaitJob(httplib::Client& c, const std::string& id) {
  const auto deadline = Clock::now() + std::chrono::seconds(600);
  json j;
  while (Clock::now() < deadline) {
    j = Get(c, "/api/v1/jobs/" + id);
    const std::string s = j["state"];
    if (s == "done" || s == "failed" || s == "cancelled") return j;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ADD_FAILURE() << "job " << id << " stuck: " << j.dump();
  return j;
}

ServedOptions Rubble() {
  ServedOptions o = WithRobot();
  o.workstation.scene_path = fs::path(TANDEM_SOURCE_DIR) / "scenes/rubble.json";
  return o;
}

// Facets of the first snapshot, taken once the executor has settled the pile.
class FacetApiTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    served_ = new ServedWorkstation("facet_api", Rubble());
    served_->executor().WaitIdle(120);
  }
  static void TearDownTestSuite() {
    delete served_;
    served_ = nullptr;
  }
  static ServedWorkstation* served_;
};
ServedWorkstation* FacetApiTest::served_ = nullptr;

/** Scene index of a named object, or -1. */
int ObjectIndex(const Workstation& ws, const std::string& name) {
  for (size_t i = 0; i < ws.scene().objects.size(); ++i) {
    if (ws.scene().objects[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int FirstWith(const json& facets, const std::string& action) {
  for (const auto& f : facets["facets"]) {
    if (f["is_support"] || f["object"].is_null()) continue;
    for (const auto& a : f["actions"]) {
      if (a["kind"] == action && a["feasible"]) return f["id"];
    }
  }
  return 0;
}

TEST_F(FacetApiTest, FacetsOfASnapshotNameTheirObjectsAndServeTheirImages) {
  auto c = served_->Client();
  const std::string sid = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json fs = Post(c, "/api/v1/snapshots/" + sid + "/facets", json::object(), 201);
  EXPECT_EQ(fs["snapshot_id"], sid);
  // The support is the snapshot's own RANSAC plane (issue 12: never the scene file's table),
  // and it is the table: its height within 1 cm of the true top's.
  EXPECT_EQ(fs["support"]["source"], "ransac");
  {
    const auto& t = served_->workstation().scene().table;
    const Eigen::Vector3d n(fs["support"]["n"][0].get<double>(),
                            fs["support"]["n"][1].get<double>(),
                            fs["support"]["n"][2].get<double>());
    const double d = fs["support"]["d"].get<double>();
    EXPECT_GT(n.z(), 0.99);
    EXPECT_NEAR(-d / n.z(), t.X_WT.translation().z(), 0.01) << fs["support"].dump();
  }
  ASSERT_GE(fs["facets"].size(), 2u) << fs.dump();
  std::set<std::string> objects;
  int supports = 0;
  for (const auto& f : fs["facets"]) {
    EXPECT_GE(f["pixel_count"].get<int>(), 200);
    EXPECT_EQ(f["axes"].size(), 3u);
    ASSERT_EQ(f["actions"].size(), 3u) << f.dump();
    if (f["is_support"]) {
      ++supports;
      for (const auto& a : f["actions"]) EXPECT_FALSE(a["feasible"]) << f.dump();
    }
    if (!f["object"].is_null()) objects.insert(f["object"].get<std::string>());
    for (const auto& a : f["actions"]) {
      EXPECT_EQ(a["feasible"].get<bool>(), a["reason"].get<std::string>().empty()) << a.dump();
    }
  }
  EXPECT_GE(supports, 1) << "the gravel table is a support facet";
  // Most of the pile's objects show up as facets of their own.
  EXPECT_GE(objects.size(), 4u) << fs.dump();
  EXPECT_EQ(Get(c, "/api/v1/facets/" + fs["id"].get<std::string>())["id"], fs["id"]);

  const std::string base = "/api/v1/facets/" + fs["id"].get<std::string>();
  const auto png = c.Get(base + "/facets.png");
  ASSERT_TRUE(png && png->status == 200);
  const auto rgba = DecodePng({png->body.begin(), png->body.end()});
  EXPECT_EQ(rgba.width(), fs["width"].get<int>());
  EXPECT_EQ(rgba.channels(), 4);
  const auto labels = c.Get(base + "/labels16.png");
  ASSERT_TRUE(labels && labels->status == 200);
  const auto l16 = DecodePng16({labels->body.begin(), labels->body.end()});
  // facets.png colors exactly the non-support facets' pixels.
  size_t colored = 0, expected = 0;
  for (int v = 0; v < l16.height(); ++v) {
    for (int u = 0; u < l16.width(); ++u) {
      colored += rgba.at(u, v, 3) > 0 ? 1 : 0;
      const int k = l16.at(u, v);
      expected += k > 0 && !fs["facets"][k - 1]["is_support"].get<bool>() ? 1 : 0;
    }
  }
  EXPECT_EQ(colored, expected);
  EXPECT_GT(colored, 1000u);
  for (const char* img : {"edges", "normals", "overlay", "mean_shift"}) {
    const auto r = c.Get(base + "/" + img + ".png");
    EXPECT_TRUE(r && r->status == 200) << img;
  }
  // The 3D view draws the facet's COG and axes.
  const int k = FirstWith(fs, "grasp");
  ASSERT_GT(k, 0);
  const auto plain = c.Get("/api/v1/view.jpg?width=320&height=240");
  const auto axes =
      c.Get("/api/v1/view.jpg?width=320&height=240&facets_id=" + fs["id"].get<std::string>() +
            "&facet=" + std::to_string(k));
  ASSERT_TRUE(plain && axes && plain->status == 200 && axes->status == 200);
  EXPECT_NE(plain->body, axes->body);
}

// Issue 9, item 8 and item 5: the work area (perceived: the support facets' extent) hides the
// floor, the bin and the wall; ids stay put across snapshots of a still scene; a grasp whose
// finger would come down on a taller neighbour is not offered, and says which.
// Its own workstation: snapshot k's depth noise is seeded by k, and which facets match across
// two snapshots depends on their noise (a rare split renames one), so the test must not
// depend on how many snapshots the suite's other tests took before it.
TEST(FacetWorkArea, TheWorkAreaHidesWhatIsOffTheTableIdsStayAndCrowdedGraspsAreNotOffered) {
  ServedWorkstation srv("facet_work_area", Rubble());
  auto c = srv.Client();
  srv.executor().WaitIdle(120);
  const std::string s1 = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json a = Post(c, "/api/v1/snapshots/" + s1 + "/facets", json::object(), 201);
  const std::string s2 = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json b = Post(c, "/api/v1/snapshots/" + s2 + "/facets", json::object(), 201);
  // The judge's truth: the table's rectangle from /state (perception never saw it).
  const json table = Get(c, "/api/v1/state")["scene"]["table"];
  const double cx = table["center_m"][0], cy = table["center_m"][1];
  const double hx = 0.5 * table["size_m"][0].get<double>(),
               hy = 0.5 * table["size_m"][1].get<double>();
  int in = 0, out = 0, crowded = 0;
  for (const auto& f : a["facets"]) {
    const bool in_area = f["in_work_area"];
    EXPECT_EQ(in_area, f["work_area_reason"].get<std::string>().empty()) << f.dump();
    if (f["is_support"]) {
      EXPECT_FALSE(in_area);
      continue;
    }
    if (!in_area) {
      ++out;
      continue;
    }
    ++in;
    // In the work area: over the table top (a 2 cm margin for the perceived edge).
    EXPECT_LT(std::abs(f["cog_m"][0].get<double>() - cx), hx + 0.02) << f.dump();
    EXPECT_LT(std::abs(f["cog_m"][1].get<double>() - cy), hy + 0.02) << f.dump();
    EXPECT_GT(f["cog_height_m"].get<double>(), 0.0) << f.dump();
    const json& grasp = f["actions"][0];
    ASSERT_EQ(grasp["kind"], "grasp");
    if (f["finger_conflicts"].get<int>() >= 20) {
      ++crowded;
      EXPECT_FALSE(grasp["feasible"]) << f.dump();
      EXPECT_NE(grasp["reason"].get<std::string>().find("facet " + f["crowded_by"].dump()),
                std::string::npos)
          << f.dump();
    }
  }
  std::printf("work area: %d facets in, %d out; %d crowded grasps withheld\n", in, out, crowded);
  EXPECT_GE(in, 4) << "the pile's objects lie in the work area";
  EXPECT_GE(out, 10) << "the floor, the bin and the wall are out of it";
  // A still scene, the same camera: a facet of the second set where one of the first lies
  // (COG within 1.5 cm) has its id. Noise may add or drop a small facet; those take free ids.
  int kept = 0, renamed = 0, unmatched = 0;
  for (const auto& f : a["facets"]) {
    if (!f["in_work_area"]) continue;
    int match = 0;
    double best = 0.015;
    for (const auto& g : b["facets"]) {
      double d = 0;
      for (int i = 0; i < 3; ++i)
        d += std::pow(f["cog_m"][i].get<double>() - g["cog_m"][i].get<double>(), 2);
      if (std::sqrt(d) < best) best = std::sqrt(d), match = g["id"];
    }
    if (match == 0) {
      ++unmatched;
    } else {
      (match == f["id"].get<int>() ? kept : renamed) += 1;
    }
  }
  std::printf(
      "stable ids: %d of %d work-area facets kept their id, %d renamed, %d not seen again\n", kept,
      in, renamed, unmatched);
  EXPECT_EQ(renamed, 0) << "facet ids changed across snapshots of a still scene";
  // Each snapshot fits its own support plane (RANSAC, since issue 12), a little different each
  // time, so a small facet near the table may come and go: 8 of 10 kept (9 on the true table).
  EXPECT_GE(kept, in - 2);
}

TEST_F(FacetApiTest, BadRequestsNameTheirField) {
  auto c = served_->Client();
  const std::string sid = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const std::string path = "/api/v1/snapshots/" + sid + "/facets";
  ExpectError(c, "/api/v1/snapshots/snap-nope/facets", json::object(), 404, "snapshot_id");
  ExpectError(c, path, {{"support_points_px", {{1, 2}}}}, 400, "support_points_px");
  ExpectError(c, path, {{"support_points_px", {{300, 300}, {300, 300}, {300, 300}}}}, 400,
              "support_points_px");  // collinear
  ExpectError(c, path, {{"depth_jump_m", 5}}, 400, "depth_jump_m");
  ExpectError(c, path, {{"min_facet_px", 0}}, 400, "min_facet_px");
  const json fs = Post(c, path, json::object(), 201);
  const std::string fid = fs["id"];
  ExpectError(c, "/api/v1/jobs",
              {{"facet", {{"facets_id", fid}, {"id", 9999}}}, {"action", "grasp"}}, 404,
              "facet.id");
  ExpectError(c, "/api/v1/jobs",
              {{"facet", {{"facets_id", "facets-9999"}, {"id", 1}}}, {"action", "grasp"}}, 404,
              "facet.facets_id");
  ExpectError(c, "/api/v1/jobs", {{"facet", {{"facets_id", fid}, {"id", 1}}}, {"action", "kick"}},
              400, "action");
  ExpectError(c, "/api/v1/jobs",
              {{"pixel", {{"snapshot_id", sid}, {"u", 5000}, {"v", 1}}}, {"action", "push"}}, 400,
              "pixel.u");
  // A support facet offers nothing.
  for (const auto& f : fs["facets"]) {
    if (!f["is_support"]) continue;
    ExpectError(c, "/api/v1/jobs",
                {{"facet", {{"facets_id", fid}, {"id", f["id"]}}}, {"action", "grasp"}}, 409,
                "action");
    break;
  }
  ExpectError(c, "/api/v1/clearing", {{"mode", "dance"}}, 400, "mode");
  ExpectError(c, "/api/v1/clearing", {{"max_actions", 0}}, 400, "max_actions");
}

// Its own workstation: the grasp and the push move objects, which the suite's other tests
// (stable facet ids of a still scene) must not see, whatever order they run in.
TEST(FacetJobs, AGraspOnAFacetAndAPushWhereTheOperatorPointsRunAsCompliantJobs) {
  ServedWorkstation srv("facet_jobs", Rubble());
  srv.executor().WaitIdle(120);
  auto c = srv.Client();
  const std::string sid = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json fs = Post(c, "/api/v1/snapshots/" + sid + "/facets", json::object(), 201);
  const int k = FirstWith(fs, "grasp");
  ASSERT_GT(k, 0) << fs.dump();
  const json facet = fs["facets"][k - 1];
  Workstation& ws = srv.workstation();
  const auto before = ws.object_poses();
  const json job =
      Post(c, "/api/v1/jobs",
           {{"facet", {{"facets_id", fs["id"]}, {"id", k}}}, {"action", "grasp"}}, 201);
  EXPECT_EQ(job["kind"], "compliant");
  EXPECT_EQ(job["action"], "grasp");
  const json end = WaitJob(c, job["id"]);
  ASSERT_FALSE(end["outcome"].is_null()) << end.dump();
  EXPECT_EQ(end["outcome"]["action"], "grasp");
  EXPECT_FALSE(end["outcome"]["phases"].empty());
  // Judged by physics (issue 10, item 2): the object left the table in the hand and lies in
  // the bin, where it was not before.
  EXPECT_EQ(end["state"], "done") << end.dump();
  EXPECT_EQ(end["outcome"]["status"], "success") << end.dump();
  EXPECT_TRUE(end["outcome"]["lifted"]) << end.dump();
  EXPECT_TRUE(end["outcome"]["in_bin"]) << end.dump();
  EXPECT_GT(end["outcome"]["sim_time_s"].get<double>(), 0.5);
  const int held = ObjectIndex(ws, end["outcome"]["object"].get<std::string>());
  ASSERT_GE(held, 0) << end.dump();
  EXPECT_FALSE(ws.scene().bin->Contains(before[held].translation()));
  EXPECT_TRUE(ws.scene().bin->Contains(ws.object_poses()[held].translation()))
      << ws.scene().objects[held].name << " is not in the bin";
  std::printf("grasp on facet %d (%s): %s\n", k, facet["object"].dump().c_str(),
              end["outcome"].dump().substr(0, 400).c_str());

  // "Act here" on the pixel at another facet's COG: a push.
  const std::string sid2 = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json fs2 = Post(c, "/api/v1/snapshots/" + sid2 + "/facets", json::object(), 201);
  const int p = FirstWith(fs2, "push");
  ASSERT_GT(p, 0) << fs2.dump();
  const json px = fs2["facets"][p - 1]["centroid_px"];
  const auto before_push = ws.object_poses();
  const json push = Post(c, "/api/v1/jobs",
                         {{"pixel",
                           {{"snapshot_id", sid2},
                            {"u", std::lround(px[0].get<double>())},
                            {"v", std::lround(px[1].get<double>())}}},
                          {"action", "push"}},
                         201);
  EXPECT_EQ(push["facet"], nullptr);
  const json pend = WaitJob(c, push["id"]);
  ASSERT_FALSE(pend["outcome"].is_null()) << pend.dump();
  EXPECT_EQ(pend["outcome"]["action"], "push");
  // The object under the hand moved at least 3 cm away from the robot (paper 001, 5.2: a
  // push moves it away from the base, in the support plane).
  EXPECT_EQ(pend["state"], "done") << pend.dump();
  EXPECT_EQ(pend["outcome"]["status"], "success") << pend.dump();
  const int moved = ObjectIndex(ws, pend["outcome"]["object"].get<std::string>());
  ASSERT_GE(moved, 0) << pend.dump();
  const Eigen::Vector3d target(pend["target_m"][0].get<double>(), pend["target_m"][1].get<double>(),
                               0.0);
  Eigen::Vector3d away = target - ws.scene().robot.X_WB.translation();
  away.z() = 0;
  const Eigen::Vector3d d =
      ws.object_poses()[moved].translation() - before_push[moved].translation();
  std::printf("pushed %s by (%.3f %.3f %.3f) m, %.3f m away from the base\n",
              ws.scene().objects[moved].name.c_str(), d.x(), d.y(), d.z(),
              d.dot(away.normalized()));
  EXPECT_GE(d.dot(away.normalized()), 0.03) << pend.dump();
  std::printf("push at (%s): %s\n", px.dump().c_str(),
              pend["outcome"].dump().substr(0, 400).c_str());
}

TEST_F(FacetApiTest, AClearingRunRecordsEachActionAndItsTime) {
  auto c = served_->Client();
  const json start = Post(c, "/api/v1/clearing", {{"max_actions", 1}}, 201);
  EXPECT_EQ(start["state"], "running");
  ExpectError(c, "/api/v1/clearing", {{"max_actions", 1}}, 409, "");
  ASSERT_TRUE(served_->services().clearing->Wait(600));
  const json s = Get(c, "/api/v1/clearing");
  EXPECT_EQ(s["state"], "stopped") << s.dump();
  ASSERT_EQ(s["actions"].size(), 1u) << s.dump();
  const json a = s["actions"][0];
  EXPECT_GT(a["time_s"].get<double>(), 0);
  EXPECT_GT(a["facets_on_table"].get<int>(), 0);
  EXPECT_FALSE(a["status"].get<std::string>().empty());
  EXPECT_EQ(Get(c, "/api/v1/jobs/" + a["job_id"].get<std::string>())["origin"], "clearing");
}

/**
 * A compliant `action` on the first facet that offers it, at real time, stopped by the e-stop
 * when its job reports `phase`: the joints in /state stay within 1 mrad for 30 ticks and no
 * command reaches the simulated robot (issue 10, item 3).
 */
void EStopAtPhase(const std::string& action, const std::string& phase) {
  ServedOptions o = Rubble();
  o.sim_speed = 1.0;
  ServedWorkstation srv("facet_estop_" + action + "_" + phase, o);
  srv.executor().WaitIdle(120);
  auto c = srv.Client();
  const std::string sid = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json fs = Post(c, "/api/v1/snapshots/" + sid + "/facets", json::object(), 201);
  const int k = FirstWith(fs, action);
  ASSERT_GT(k, 0) << "no facet offers " << action;
  const json job = Post(c, "/api/v1/jobs",
                        {{"facet", {{"facets_id", fs["id"]}, {"id", k}}},
                         {"action", action},
                         {"confirm_first", false}},
                        201);
  const std::string id = job["id"];
  const json j = WaitRunningAt(c, id, phase);
  ASSERT_EQ(j["state"], "running") << action << " never reached " << phase << ": " << j.dump();
  ASSERT_EQ(j["stage"], phase) << j.dump();
  EXPECT_GT(JointMotion(c, 60), 1e-4) << "nothing moved during " << phase;
  EXPECT_TRUE(Post(c, "/api/v1/estop", json::object(), 200)["engaged"]);
  ExpectFrozen(c, action + " stopped at " + phase, &srv.executor());
  EXPECT_EQ(WaitJob(c, id)["state"], "cancelled");
}

class EStopAtGraspPhase : public ::testing::TestWithParam<const char*> {};
TEST_P(EStopAtGraspPhase, FreezesTheArm) { EStopAtPhase("grasp", GetParam()); }
INSTANTIATE_TEST_SUITE_P(CompliantGrasp, EStopAtGraspPhase,
                         ::testing::Values("launch", "guarded_move", "close", "lift", "transport",
                                           "drop", "home"),
                         [](const auto& info) { return std::string(info.param); });

TEST(FacetEStop, TheEStopFreezesAPush) { EStopAtPhase("push", "push"); }

// Issue 10, item 3: the e-stop during a compliant grasp and during the clearing task freezes
// the arm (30 ticks within 1 mrad) and ends the job cancelled; the clearing task stops.
TEST(FacetEStop, TheEStopFreezesACompliantGraspAndTheClearingTask) {
  ServedOptions o = Rubble();
  o.sim_speed = 1.0;  // real time: the motion is under way when the stop comes
  ServedWorkstation srv("facet_estop", o);
  srv.executor().WaitIdle(120);
  auto c = srv.Client();
  const std::string sid = Post(c, "/api/v1/snapshots", json::object(), 201)["id"];
  const json fs = Post(c, "/api/v1/snapshots/" + sid + "/facets", json::object(), 201);
  const int k = FirstWith(fs, "grasp");
  ASSERT_GT(k, 0);
  const json job =
      Post(c, "/api/v1/jobs",
           {{"facet", {{"facets_id", fs["id"]}, {"id", k}}}, {"action", "grasp"}}, 201);
  const std::string id = job["id"];
  json j;
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  do {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    j = Get(c, "/api/v1/jobs/" + id);
  } while (Clock::now() < deadline &&
           !(j["state"] == "running" && j["progress"].get<double>() > 0.05));
  ASSERT_EQ(j["state"], "running") << j.dump();
  EXPECT_GT(JointMotion(c, 150), 1e-3) << "the arm was not moving: the freeze would prove nothing";
  EXPECT_TRUE(Post(c, "/api/v1/estop", json::object(), 200)["engaged"]);
  ExpectFrozen(c, "a compliant grasp at " + j["stage"].get<std::string>());
  EXPECT_EQ(WaitJob(c, id)["state"], "cancelled");
  EXPECT_FALSE(Post(c, "/api/v1/estop/release", json::object(), 200)["engaged"]);

  // The clearing task: stopped while its first job moves the arm.
  Post(c, "/api/v1/clearing", {{"max_actions", 3}}, 201);
  std::string cj;
  const auto deadline2 = Clock::now() + std::chrono::seconds(120);
  while (cj.empty() && Clock::now() < deadline2) {
    const json jobs = Get(c, "/api/v1/jobs");
    for (const auto& x : jobs["jobs"])
      if (x["origin"] == "clearing" && x["state"] == "running" &&
          x["progress"].get<double>() > 0.05)
        cj = x["id"];
    if (cj.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_GT(JointMotion(c, 150), 1e-3) << "the clearing's arm was not moving";
  ASSERT_FALSE(cj.empty()) << "the clearing task never moved the arm: "
                           << Get(c, "/api/v1/clearing").dump().substr(0, 1500);
  EXPECT_TRUE(Post(c, "/api/v1/estop", json::object(), 200)["engaged"]);
  ExpectFrozen(c, "the clearing task's job");
  EXPECT_EQ(WaitJob(c, cj)["state"], "cancelled");
  ASSERT_TRUE(srv.services().clearing->Wait(60));
  EXPECT_NE(Get(c, "/api/v1/clearing")["state"], "running");
  // Still frozen once the task has given up: it sent nothing more.
  ExpectFrozen(c, "after the clearing task stopped");
}

}  // namespace
}  // namespace tandem::app
