// Paper 002's selection on the page: the table view and voice selection.
#include "app/voice_routes.h"

#include <algorithm>
#include <chrono>

#include "app/table_command.h"
#include "common/image_io.h"
#include "server/http_types.h"
#include "task/fetch_back.h"
#include "voice/audio.h"

namespace tandem::app {
namespace {

using nlohmann::json;
using server::HttpError;
using server::Method;
using server::Request;
using server::Response;

std::string ToString(const std::vector<uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

std::shared_ptr<const TableView> TableOr404(TableService& tables, const std::string& id,
                                            const char* field) {
  auto view = tables.Get(id);
  if (!view) throw HttpError(404, "not_found", "no snapshot with id '" + id + "'", field);
  return view;
}

std::vector<int> Matching(const perception::TableScene& scene, const task::ObjectQuery& q) {
  std::vector<int> ids;
  for (const auto& o : scene.objects) {
    if (q.Matches(o)) ids.push_back(o.id);
  }
  return ids;
}

/** The objects a command names, or null when it names none (cancel, strategy). */
json SelectionJson(const voice::VoiceCommand& c, const perception::TableScene& scene) {
  if (c.kind != voice::VoiceCommand::Kind::kSelect && c.kind != voice::VoiceCommand::Kind::kPick) {
    return nullptr;
  }
  std::string error;
  const auto target = task::ParseObjectQuery(c.target, &error);
  if (!target) return {{"query", c.target}, {"object_ids", json::array()}, {"error", error}};
  json out = {{"query", target->Describe()},
              {"object_ids", Matching(scene, *target)},
              {"behind_ids", json::array()},
              {"row", target->row ? json(perception::RowName(*target->row)) : json(nullptr)}};
  if (!c.behind.empty()) {
    const auto behind = task::ParseObjectQuery(c.behind, &error);
    if (behind) {
      out["behind"] = behind->Describe();
      out["behind_ids"] = Matching(scene, *behind);
    }
  }
  return out;
}

std::string LabelsPng(const LabelImage& labels) {
  Image<uint8_t> ids(labels.width(), labels.height(), 1);
  for (size_t i = 0; i < labels.size(); ++i) {
    ids.data()[i] = static_cast<uint8_t>(std::min<int>(labels.data()[i], 255));
  }
  return ToString(EncodePng(ids));
}

}  // namespace

TableService::TableService(Workstation& workstation, size_t keep)
    : ws_(workstation), keep_(std::max<size_t>(1, keep)) {}

std::shared_ptr<const TableView> TableService::Get(const std::string& snapshot_id) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& v : views_) {
      if (v->snapshot_id == snapshot_id) return v;
    }
  }
  const auto snap = ws_.FindSnapshot(snapshot_id);
  if (!snap) return nullptr;
  auto view = std::make_shared<TableView>();
  view->snapshot_id = snapshot_id;
  // A simulated robot's snapshot places the camera over the floor (encoders and odometry);
  // a replayed recording does not (as `tandem table --base-frame auto`).
  view->scene = perception::AnalyseTable(*snap, snap->source == "sim", {});
  view->overlay_png = ToString(EncodePng(ObjectsOverGray(snap->color, view->scene)));
  view->labels_png = LabelsPng(view->scene.labels);
  std::lock_guard<std::mutex> lock(mutex_);
  views_.push_back(view);
  if (views_.size() > keep_) views_.erase(views_.begin());
  return view;
}

voice::CommandVocabulary VocabularyOf(const perception::TableScene& scene) {
  voice::CommandVocabulary v;
  for (const auto& o : scene.objects) {
    v.rows.emplace_back(perception::RowName(o.row));
    v.colors.push_back(o.color);
    v.kinds.push_back(o.kind);
  }
  for (auto* list : {&v.rows, &v.colors, &v.kinds}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  return v;
}

json TableViewJson(const TableView& view) {
  json j = TableSceneJson(view.scene, {});
  const std::string base = "/api/v1/snapshots/" + view.snapshot_id;
  j["snapshot"] = view.snapshot_id;
  j["width"] = view.scene.labels.width();
  j["height"] = view.scene.labels.height();
  json blocking = json::object();
  for (const auto& o : view.scene.objects) {
    if (const auto b = perception::BlockingObject(view.scene, o.id)) {
      blocking[std::to_string(o.id)] = *b;
    }
  }
  j["blocking"] = blocking;
  j["grammar_words"] = voice::CommandGrammar(VocabularyOf(view.scene)).words;
  j["urls"] = {{"overlay", base + "/table.png"}, {"labels", base + "/table_labels.png"}};
  return j;
}

json VoiceAnswerJson(const voice::Recognition& r, const perception::TableScene& scene) {
  json words = json::array();
  for (const auto& w : r.words) {
    words.push_back({{"word", w.word}, {"start_s", w.start_s}, {"end_s", w.end_s}});
  }
  json j = {{"phrase", r.phrase},
            {"accepted", r.accepted},
            {"reason", r.reason},
            {"words", words},
            {"open_gap_per_frame", r.open_gap_per_frame},
            {"unexplained_fraction", r.unexplained_fraction},
            {"audio_s", r.audio_s},
            {"decode_ms", r.decode_ms},
            {"command", nullptr},
            {"selection", nullptr}};
  if (!r.accepted) return j;
  std::string error;
  const auto c = voice::ParseVoiceCommand(r.phrase, &error);
  if (!c) {  // the grammar's phrases all parse; a mismatch is ours, said plainly
    j["accepted"] = false;
    j["reason"] = "heard \"" + r.phrase + "\" but cannot read it as a command: " + error;
    return j;
  }
  j["command"] = {{"kind", voice::CommandKindName(c->kind)},
                  {"target", c->target},
                  {"behind", c->behind},
                  {"strategy", c->strategy}};
  j["selection"] = SelectionJson(*c, scene);
  return j;
}

std::shared_ptr<voice::Recognizer> VoiceEngine::Get(std::string* error) {
  std::call_once(opened_, [this] { recognizer_ = voice::Recognizer::Open({}, &error_); });
  if (!recognizer_ && error != nullptr) *error = error_;
  return recognizer_;
}

void RegisterVoiceRoutes(server::HttpServer& srv, std::shared_ptr<TableService> tables,
                         std::shared_ptr<VoiceEngine> voice) {
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/table", [tables](const Request& req) {
    return Response::Json(TableViewJson(*TableOr404(*tables, req.path_params.at("id"), "id")));
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/table.png", [tables](const Request& req) {
    return Response::Bytes("image/png",
                           TableOr404(*tables, req.path_params.at("id"), "id")->overlay_png);
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/table_labels.png", [tables](const Request& req) {
    return Response::Bytes("image/png",
                           TableOr404(*tables, req.path_params.at("id"), "id")->labels_png);
  });
  srv.Handle(Method::kPost, "/api/v1/voice", [tables, voice](const Request& req) {
    std::string error;
    const std::shared_ptr<voice::Recognizer> recognizer = voice->Get(&error);
    if (!recognizer) {
      throw HttpError(503, "unavailable",
                      "no speech model (" + error + "): install it with ./tandem.sh install");
    }
    const auto it = req.query.find("snapshot");
    if (it == req.query.end() || it->second.empty()) {
      throw HttpError(400, "missing_field",
                      "name the snapshot whose table the phrase is about: ?snapshot=ID",
                      "snapshot");
    }
    const auto view = TableOr404(*tables, it->second, "snapshot");
    voice::AudioError audio_error;
    const auto audio = voice::DecodeAudio(req.body, recognizer->sample_rate(), {}, &audio_error);
    if (!audio) throw HttpError(400, "invalid_audio", audio_error.message, audio_error.field);
    voice::Grammar grammar = voice::CommandGrammar(VocabularyOf(view->scene));
    const auto unknown = recognizer->UnknownWords(grammar.words);
    if (!unknown.empty()) {  // a color word the dictionary lacks: leave it out of the grammar
      voice::CommandVocabulary v = VocabularyOf(view->scene);
      for (auto* list : {&v.rows, &v.colors, &v.kinds}) {
        std::erase_if(*list, [&](const std::string& w) {
          return std::find(unknown.begin(), unknown.end(), w) != unknown.end();
        });
      }
      grammar = voice::CommandGrammar(v);
    }
    json j = VoiceAnswerJson(recognizer->Recognize(*audio, grammar), view->scene);
    j["snapshot"] = view->snapshot_id;
    return Response::Json(j);
  });
}

}  // namespace tandem::app
