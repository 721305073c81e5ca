#include "app/job_record.h"

#include <limits>

#include "store/store.h"
#include "store/table.h"

namespace tandem::app {
namespace {

constexpr const char* kJobsV1 = R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  job_id TEXT NOT NULL,
  created_unix_ms INTEGER NOT NULL,
  finished_unix_ms INTEGER NOT NULL,
  object TEXT NOT NULL,
  origin TEXT NOT NULL,
  state TEXT NOT NULL,
  status TEXT NOT NULL,
  lifted INTEGER NOT NULL,
  placed INTEGER NOT NULL,
  minor_collisions INTEGER NOT NULL,
  major_collisions INTEGER NOT NULL,
  job_json TEXT NOT NULL
);
CREATE INDEX jobs_by_time ON jobs(finished_unix_ms);
)sql";

store::Columns<JobRecord> JobColumns() {
  store::Columns<JobRecord> c("jobs");
  c.Add("job_id", &JobRecord::job_id);
  c.Add("created_unix_ms", &JobRecord::created_unix_ms);
  c.Add("finished_unix_ms", &JobRecord::finished_unix_ms);
  c.Add("object", &JobRecord::object).Add("origin", &JobRecord::origin);
  c.Add("state", &JobRecord::state).Add("status", &JobRecord::status);
  c.Add("lifted", &JobRecord::lifted).Add("placed", &JobRecord::placed);
  c.Add("minor_collisions", &JobRecord::minor_collisions);
  c.Add("major_collisions", &JobRecord::major_collisions);
  c.Add("job_json", &JobRecord::job_json);
  return c;
}

std::unique_ptr<store::Store> OpenStore(const std::filesystem::path& data_dir) {
  store::StoreParams params;
  params.migrations = JobMigrations();
  return store::Store::Open(data_dir, params);
}

}  // namespace

std::vector<store::Migration> JobMigrations() { return {{"jobs", 1, "create jobs", kJobsV1}}; }

// Member order matters: the table's statements are finalized before the store closes.
struct JobRecorder::Impl {
  explicit Impl(const std::filesystem::path& data_dir)
      : db(OpenStore(data_dir)), jobs(*db, JobColumns()) {}
  std::unique_ptr<store::Store> db;
  store::Table<JobRecord> jobs;
};

JobRecorder::JobRecorder(const std::filesystem::path& data_dir)
    : impl_(std::make_unique<Impl>(data_dir)) {}

JobRecorder::~JobRecorder() = default;

void JobRecorder::Record(const JobRecord& record) { impl_->jobs.Append(record); }

std::vector<JobRecord> JobRecorder::List() {
  store::RowQuery query;
  query.oldest_first = true;
  query.limit = std::numeric_limits<int64_t>::max();
  std::vector<JobRecord> out;
  for (auto& row : impl_->jobs.List(query)) out.push_back(std::move(row.record));
  return out;
}

}  // namespace tandem::app
