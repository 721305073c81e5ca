// The outcomes' typed statuses and their API words (task/statuses.h): every value has its own
// word, and the words are the ones the API, the job records and the page have always used.
#include "task/statuses.h"

#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace tandem::task {
namespace {

template <typename E>
std::vector<std::string> Names(int count) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.push_back(StatusName(static_cast<E>(i)));
  return names;
}

void ExpectDistinctWords(const std::vector<std::string>& names) {
  const std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
  for (const std::string& n : names) {
    EXPECT_NE(n, "?");
    EXPECT_EQ(n.find_first_not_of("abcdefghijklmnopqrstuvwxyz_"), std::string::npos) << n;
  }
}

TEST(Statuses, EveryValueHasItsOwnApiWord) {
  const auto pick = Names<PickStatus>(10);
  EXPECT_EQ(pick, (std::vector<std::string>{"success", "planned", "unknown_object", "no_grasps",
                                            "unreachable", "planning_failed", "grasp_failed",
                                            "place_failed", "cancelled", "invalid_request"}));
  ExpectDistinctWords(pick);
  EXPECT_EQ(Names<StageStatus>(7),
            (std::vector<std::string>{"done", "skipped", "unreachable", "planning_failed",
                                      "grasp_failed", "place_failed", "cancelled"}));
  EXPECT_EQ(Names<DriveStatus>(6),
            (std::vector<std::string>{"done", "unreachable", "blocked", "cancelled",
                                      "unknown_object", "invalid_request"}));
  EXPECT_EQ(Names<HeadStatus>(5), (std::vector<std::string>{"done", "out_of_limits", "unreachable",
                                                            "cancelled", "invalid_request"}));
  EXPECT_EQ(Names<CompliantStatus>(8),
            (std::vector<std::string>{"success", "unreachable", "no_contact", "grasp_failed",
                                      "nothing_moved", "cancelled", "invalid_request", "failed"}));
  EXPECT_EQ(Names<PhaseStatus>(4),
            (std::vector<std::string>{"done", "skipped", "failed", "cancelled"}));
  EXPECT_EQ(Names<MotionStatus>(5), (std::vector<std::string>{"success", "blocked", "at_limit",
                                                              "cancelled", "invalid_request"}));
  for (const auto& names :
       {Names<StageStatus>(7), Names<DriveStatus>(6), Names<HeadStatus>(5),
        Names<CompliantStatus>(8), Names<PhaseStatus>(4), Names<MotionStatus>(5)}) {
    ExpectDistinctWords(names);
  }
}

TEST(Statuses, PrintAsTheirWord) {
  std::ostringstream os;
  os << PickStatus::kPlaceFailed << " " << DriveStatus::kBlocked;
  EXPECT_EQ(os.str(), "place_failed blocked");
}

}  // namespace
}  // namespace tandem::task
