#pragma once
/**
 * @file Paper 002's selection on the page (section 5.2): the table, its objects and rows of a
 * snapshot (the segmentation view the operator clicks: a row, then an object), and voice
 * selection: the operator's push-to-talk phrase decoded against a grammar of that table's
 * words, parsed into a command, and resolved to the objects it names.
 *
 *   GET  /api/v1/snapshots/{id}/table             the table JSON (cached per snapshot)
 *   GET  /api/v1/snapshots/{id}/table.png         the frame in gray, objects tinted by row
 *   GET  /api/v1/snapshots/{id}/table_labels.png  8-bit object ids per pixel (0 = none)
 *   POST /api/v1/voice?snapshot=ID                body: an audio file (WAV, 16 kHz mono from
 *                                                 the page; any rate libsndfile reads)
 */

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/workstation.h"
#include "perception/table_scene.h"
#include "server/http_server.h"
#include "voice/command_grammar.h"
#include "voice/recognizer.h"

namespace tandem::app {

/** One snapshot's table as the page shows it. */
struct TableView {
  std::string snapshot_id;
  perception::TableScene scene;
  std::string overlay_png;  ///< ObjectsOverGray
  std::string labels_png;   ///< 8-bit ids
};

/** Tables of snapshots, analysed on first use and kept for the latest few. Thread-safe. */
class TableService {
 public:
  explicit TableService(Workstation& workstation, size_t keep = 8);
  /** nullptr for an unknown snapshot. */
  std::shared_ptr<const TableView> Get(const std::string& snapshot_id);

 private:
  Workstation& ws_;
  size_t keep_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<const TableView>> views_;  // newest last
};

/** The words of a table the operator can say: its rows, colors and kinds. */
voice::CommandVocabulary VocabularyOf(const perception::TableScene& scene);

/** The JSON of GET .../table. */
nlohmann::json TableViewJson(const TableView& view);

/**
 * A recognition as the page shows it: phrase, accepted/reason, the measures, the command and
 * the objects of `scene` it names (`selection`: query, object_ids, behind_ids, row).
 */
nlohmann::json VoiceAnswerJson(const voice::Recognition& r, const perception::TableScene& scene);

/**
 * The speech recognizer, opened on the first phrase (loading the model takes ~0.2 s, which
 * neither `tandem serve`'s start nor a page without voice should pay). Thread-safe.
 */
class VoiceEngine {
 public:
  /** Null, and *error saying why, when the model cannot be loaded (checked once). */
  std::shared_ptr<voice::Recognizer> Get(std::string* error);

 private:
  std::once_flag opened_;
  std::shared_ptr<voice::Recognizer> recognizer_;
  std::string error_;
};

/**
 * Registers the routes above. Without the speech model (pocketsphinx-en-us not installed)
 * POST /voice answers 503 saying so.
 */
void RegisterVoiceRoutes(server::HttpServer& server, std::shared_ptr<TableService> tables,
                         std::shared_ptr<VoiceEngine> voice);

/** `tandem voice` (voice_command.cc): one phrase decoded against a table's grammar. */
extern const char* const kVoiceUsage;
int RunVoiceCommand(const std::vector<std::string>& args);

}  // namespace tandem::app
