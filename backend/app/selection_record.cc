#include "app/selection_record.h"

#include <limits>

#include "app/selection_migrations.h"
#include "store/store.h"
#include "store/table.h"

namespace tandem::app {
namespace {

store::Columns<SelectionRecord> SelectionColumns() {
  store::Columns<SelectionRecord> c("selections");
  c.Add("selection_id", &SelectionRecord::selection_id);
  c.Add("snapshot_id", &SelectionRecord::snapshot_id);
  c.Add("revision", &SelectionRecord::revision).Add("operation", &SelectionRecord::operation);
  c.Add("time_unix_ms", &SelectionRecord::time_unix_ms);
  c.Add("rect_json", &SelectionRecord::rect_json)
      .Add("strokes_json", &SelectionRecord::strokes_json);
  c.Add("mode", &SelectionRecord::mode).Add("status", &SelectionRecord::status);
  c.Add("area_px", &SelectionRecord::area_px).Add("timings_json", &SelectionRecord::timings_json);
  return c;
}

std::unique_ptr<store::Store> OpenStore(const std::filesystem::path& data_dir) {
  store::StoreParams params;
  params.migrations = SelectionMigrations();
  return store::Store::Open(data_dir, params);
}

}  // namespace

// Member order matters: the table's statements are finalized before the store closes.
struct SelectionRecorder::Impl {
  explicit Impl(const std::filesystem::path& data_dir)
      : db(OpenStore(data_dir)), selections(*db, SelectionColumns()) {}
  std::unique_ptr<store::Store> db;
  store::Table<SelectionRecord> selections;
};

SelectionRecorder::SelectionRecorder(const std::filesystem::path& data_dir)
    : impl_(std::make_unique<Impl>(data_dir)) {}

SelectionRecorder::~SelectionRecorder() = default;

void SelectionRecorder::Record(const SelectionRecord& record) { impl_->selections.Append(record); }

std::vector<SelectionRecord> SelectionRecorder::List(const std::string& selection_id) {
  store::RowQuery query;
  if (!selection_id.empty()) query.where.push_back({"selection_id", selection_id});
  query.oldest_first = true;
  query.limit = std::numeric_limits<int64_t>::max();
  std::vector<SelectionRecord> out;
  for (auto& row : impl_->selections.List(query)) out.push_back(std::move(row.record));
  return out;
}

}  // namespace tandem::app
