#include "qaview/memory/recall.hpp"

#include <algorithm>
#include <exception>
#include <functional>
#include <future>
#include <iomanip>
#include <map>
#include <mutex>
#include <sstream>
#include <unordered_set>

#include "memory/detail/recall_verdict.hpp"
#include "qaview/base/scene_field.hpp"
#include "qaview/core/stopwatch.hpp"
#include "qaview/visibility/score_ranking.hpp"

namespace qaview::memory {

Validation RecallOptions::validate() const {
  if (auto v = nested("scorer", scorer.validate())) return v;
  if (would_see < 0) return invalid("would_see", "must be >= 0");
  return nested("presence", presence.validate());
}

std::string to_string(RecallStatus status) {
  switch (status) {
    case RecallStatus::Answered:
      return "answered";
    case RecallStatus::MemoryEmpty:
      return "memory_empty";
    case RecallStatus::NotVisible:
      return "not_visible";
    case RecallStatus::NotAQuestion:
      return "not_a_question";
  }
  return "unknown";
}

namespace {

using FieldSource = std::function<std::shared_ptr<const world::InformationField>(const world::Descriptor&)>;

/// The combined scores of `scorer`'s viewpoints for the descriptors (the options'
/// combination, as pipeline::answer combines them). Descriptors weighed by the same field ("occupied" and "empty" share
/// the person prior's) are scored once: for Eq. 3 (max) their weight is the largest probability, for Eq. 2 (sum) the
/// sum, which combines to the same scores.
visibility::ScoreResult score_with(const visibility::ViewpointScorer& scorer, const base::Scene& scene,
                                   const std::vector<language::ScoredDescriptor>& descriptors,
                                   const RecallOptions& options, const Progress& progress,
                                   const FieldSource& field_of = {}) {
  std::vector<world::Descriptor> fields;
  std::vector<visibility::ScoreResult> per_field;
  std::vector<double> weights;
  const std::size_t n = options.combination == base::Combination::Best ? 1 : descriptors.size();
  for (std::size_t k = 0; k < n; ++k) {
    const world::Descriptor f = base::field_descriptor(scene, descriptors[k].descriptor());
    const double p = descriptors[k].score;
    const auto same = std::find(fields.begin(), fields.end(), f);
    if (same != fields.end()) {
      double& w = weights[static_cast<std::size_t>(same - fields.begin())];
      w = options.combination == base::Combination::Sum ? w + p : std::max(w, p);
      continue;
    }
    fields.push_back(f);
    weights.push_back(p);
    per_field.push_back(field_of ? scorer.score(*field_of(f), progress)
                                 : scorer.score(base::scene_field(scene, scene.voxels, f), progress));
  }
  if (per_field.size() > 1 || weights.front() == 1.0)
    return base::combine_scores(per_field, weights, options.combination);
  visibility::ScoreResult r = std::move(per_field.front());  // one field: its scores, weighed
  for (auto& v : r.ranked) v.score *= weights.front();
  visibility::rank_scores(r);
  return r;
}

/// The same over `viewpoints` with a scorer built for them.
visibility::ScoreResult score_viewpoints(const base::Scene& scene, std::vector<topology::Viewpoint> viewpoints,
                                         const std::vector<language::ScoredDescriptor>& descriptors,
                                         const RecallOptions& options, const Progress& progress) {
  const visibility::ViewpointScorer scorer(scene.voxels, std::move(viewpoints), scene.camera, options.scorer);
  return score_with(scorer, scene, descriptors, options, progress);
}

/// The scores of the visited viewpoints among `all` (the same viewpoints: the memory is bound to
/// the map's), re-ranked.
visibility::ScoreResult visited_among(const visibility::ScoreResult& all, const std::vector<Observation>& visited) {
  std::unordered_set<int> ids;
  for (const auto& o : visited) ids.insert(o.viewpoint_id);
  visibility::ScoreResult out;
  out.status = all.status;
  out.stats = all.stats;
  for (const auto& v : all.ranked)
    if (ids.count(v.viewpoint_id)) out.ranked.push_back(v);
  visibility::rank_scores(out);
  return out;
}

/// How a recall gets its scores: every viewpoint's, and the visited ones'; and what its verdict
/// needs (the fields, a ray caster; recall_with adds every viewpoint's scores).
struct Scoring {
  std::function<visibility::ScoreResult(const std::vector<language::ScoredDescriptor>&)> all;
  std::function<visibility::ScoreResult(const std::vector<language::ScoredDescriptor>&,
                                        const std::vector<Observation>&)>
      visited;
  detail::VerdictInputs verdict;
};

/// What a recall's message adds when the question was not in the past tense.
std::string tense_note(const RecallResult& r) {
  return r.retrospective ? "" : " (the question is not in the past tense: answered from memory anyway)";
}

/// The message of an answered recall: which stored image, taken when.
std::string answered_message(const RecallResult& r) {
  return "the image of viewpoint " + std::to_string(r.observation->viewpoint_id) + " taken " +
         iso8601(r.observation->time) + tense_note(r);
}

/// The verdict (when a detector is given), then the answer: for a "yes" the decisive image.
void settle_verdict(const base::Scene& scene, const ImageMemory& memory, const RecallOptions& options,
                    const detail::VerdictInputs& inputs, RecallResult& r) {
  const Stopwatch lap;
  detail::recall_verdict(scene, memory, options, inputs, r);
  r.timing.verdict_s = lap.seconds();
  const auto& v = r.verdict;
  if (!r.answered() || v.decisive < 0) return;
  const execution::Evidence& e = v.evidence[static_cast<std::size_t>(v.decisive)];
  if (e.viewpoint_id == r.observation->viewpoint_id) return;
  const auto o = std::find_if(r.visited.begin(), r.visited.end(),
                              [&](const Observation& x) { return x.viewpoint_id == e.viewpoint_id; });
  const auto s = std::find_if(r.scores.ranked.begin(), r.scores.ranked.end(),
                              [&](const auto& x) { return x.viewpoint_id == e.viewpoint_id; });
  r.observation = *o;
  r.best = *s;
  r.image = e.image.image;
  r.message = answered_message(r);
}

RecallResult recall_with(const base::Scene& scene, const ImageMemory& memory, const base::Query& query,
                         const RecallOptions& options, const Progress& progress, const Scoring& scoring) {
  throw_if_invalid(options.validate(), "RecallOptions");
  const Stopwatch total;
  Stopwatch lap;
  RecallResult r;
  r.question = query.question;
  r.at = options.at;
  const base::Query parsed = base::parse_query(scene, query, options.parser);
  r.parse = parsed.parse;
  r.descriptors = base::query_descriptors(parsed);
  r.timing.parse_s = lap.restart();
  // Every viewpoint's scores, once: would-go, and the verdict's observable cells.
  std::optional<visibility::ScoreResult> all_kept;
  detail::VerdictInputs verdict = scoring.verdict;
  verdict.all = [&]() -> const visibility::ScoreResult& {
    if (!all_kept) all_kept = scoring.all(r.descriptors);
    return *all_kept;
  };
  const auto finish = [&](RecallStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    settle_verdict(scene, memory, options, verdict, r);
    r.timing.total_s = total.seconds();
    return std::move(r);  // every return goes through here, once
  };
  if (r.parse && !r.parse->valid) return finish(RecallStatus::NotAQuestion, r.parse->reason);
  if (r.descriptors.empty()) return finish(RecallStatus::NotAQuestion, "no descriptor to score");
  r.retrospective = !r.parse || r.parse->retrospective();

  // Every viewpoint scored now: where the robot would drive, and which unvisited viewpoints see
  // the location (named when no visited one does). That score does not depend on the memory, so
  // with would-go it runs on another thread while the memory is queried: a recall then takes the
  // longer of the two, not their sum.
  double would_go_s = 0;
  std::future<visibility::ScoreResult> all_scores;
  if (options.would_go)
    all_scores = std::async(std::launch::async, [&] {
      const Stopwatch w;
      auto all = scoring.all(r.descriptors);
      would_go_s = w.seconds();
      return all;
    });
  r.visited = memory.latest(options.at);
  r.timing.memory_s = lap.restart();
  bool scored_all = false;
  const auto score_all = [&] {
    const Stopwatch w;
    const auto& all = all_kept.emplace(all_scores.valid() ? all_scores.get() : scoring.all(r.descriptors));
    r.would_go = all.best;
    std::unordered_set<int> visited;
    for (const auto& o : r.visited) visited.insert(o.viewpoint_id);
    for (const auto& v : all.ranked) {
      if (static_cast<int>(r.would_see.size()) >= options.would_see || v.score <= 0) break;
      if (!visited.count(v.viewpoint_id)) r.would_see.push_back(v);
    }
    r.timing.would_go_s = std::max(would_go_s, w.seconds());
    lap.restart();
    scored_all = true;
  };
  if (options.would_go) score_all();
  progress.throw_if_cancelled();
  const std::string tense = tense_note(r);
  if (r.visited.empty())
    return finish(RecallStatus::MemoryEmpty, std::string("the memory holds no image") +
                                                 (options.at ? " as of " + iso8601(*options.at) : "") + tense);

  r.scores = scoring.visited(r.descriptors, r.visited);
  r.timing.score_s = lap.restart();
  if (!r.scores.best) {
    if (!scored_all) score_all();
    std::string which;
    for (const auto& v : r.would_see) which += (which.empty() ? "" : ", ") + std::to_string(v.viewpoint_id);
    return finish(RecallStatus::NotVisible,
                  "none of the " + std::to_string(r.visited.size()) + " visited viewpoints sees the location" +
                      (which.empty() ? std::string(" (nor does any other)") : " (viewpoints " + which + " would)") +
                      tense);
  }
  // The best visited viewpoint whose image can be read: a record whose image is missing or
  // refused (changed on disk, not a name of the memory) gives way to the next best one.
  std::exception_ptr first_failure;
  for (const auto& s : r.scores.ranked) {
    if (s.score <= 0) break;
    const auto it = std::find_if(r.visited.begin(), r.visited.end(),
                                 [&](const Observation& o) { return o.viewpoint_id == s.viewpoint_id; });
    if (it == r.visited.end()) continue;
    try {
      r.image = memory.load_image(*it);
    } catch (const IoError&) {
      if (!first_failure) first_failure = std::current_exception();
    } catch (const FormatError&) {
      if (!first_failure) first_failure = std::current_exception();
    }
    if (!r.image) {
      r.unreadable.push_back(s.viewpoint_id);
      continue;
    }
    r.best = s;
    r.observation = *it;
    break;
  }
  if (!r.image) std::rethrow_exception(first_failure);
  r.timing.image_s = lap.restart();
  std::string message = answered_message(r);
  if (!r.unreadable.empty()) {
    std::string which;
    for (const int v : r.unreadable) which += (which.empty() ? "" : ", ") + std::to_string(v);
    message += " (the stored image of better viewpoint" + std::string(r.unreadable.size() > 1 ? "s " : " ") + which +
               " could not be read)";
  }
  return finish(RecallStatus::Answered, message);
}

}  // namespace

RecallResult recall(const base::Scene& scene, const ImageMemory& memory, const base::Query& query,
                    const RecallOptions& options, const Progress& progress) {
  Scoring scoring;
  scoring.all = [&](const std::vector<language::ScoredDescriptor>& d) {
    return score_viewpoints(scene, scene.topomap.viewpoints(), d, options, progress);
  };
  // The visited viewpoints' scorer stays for the verdict (what each of them sees).
  std::optional<visibility::ViewpointScorer> visited_scorer;
  scoring.visited = [&](const std::vector<language::ScoredDescriptor>& d, const std::vector<Observation>& visited) {
    std::vector<topology::Viewpoint> viewpoints;
    viewpoints.reserve(visited.size());
    for (const auto& o : visited)
      viewpoints.push_back({o.viewpoint_id, o.place_id, o.viewpoint_x, o.viewpoint_y, o.viewpoint_theta});
    visited_scorer.emplace(scene.voxels, std::move(viewpoints), scene.camera, options.scorer);
    return score_with(*visited_scorer, scene, d, options, progress);
  };
  scoring.verdict.field = [&](const world::Descriptor& f) {
    return std::make_shared<const world::InformationField>(base::scene_field(scene, scene.voxels, f));
  };
  // The verdict casts through the visited scorer's (it exists whenever there are images to check).
  scoring.verdict.caster = [&]() -> const visibility::RayCaster& { return visited_scorer->caster(); };
  return recall_with(scene, memory, query, options, progress, scoring);
}

struct Recaller::FieldCache {
  std::mutex mutex;
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const world::InformationField>> fields;
};

Recaller::Recaller(const base::Scene& scene, const visibility::ScorerOptions& scorer, bool index,
                   const Progress& progress)
    : scene_(scene),
      scorer_(std::make_unique<visibility::ViewpointScorer>(scene.voxels, scene.topomap.viewpoints(), scene.camera,
                                                            scorer)),
      fields_(std::make_unique<FieldCache>()) {
  if (index) scorer_->build_index(progress);
}

Recaller::~Recaller() = default;
Recaller::Recaller(Recaller&&) noexcept = default;

RecallResult Recaller::recall(const ImageMemory& memory, const base::Query& query, const RecallOptions& options,
                              const Progress& progress) const {
  // Every viewpoint is scored once (a sparse sum per viewpoint with the index); the visited
  // ones are picked from it, and would-go is its best.
  std::optional<visibility::ScoreResult> all;
  const FieldSource field_of = [this](const world::Descriptor& f) {
    // The fields of the scene's M3D, computed once per descriptor for the Recaller's life.
    const std::scoped_lock lock(fields_->mutex);
    auto& cached = fields_->fields[{f.location, f.target}];
    if (!cached) cached = std::make_shared<const world::InformationField>(base::scene_field(scene_, scene_.voxels, f));
    return cached;
  };
  const auto score_all = [&](const std::vector<language::ScoredDescriptor>& d) -> const visibility::ScoreResult& {
    if (!all) all = score_with(*scorer_, scene_, d, options, progress, field_of);
    return *all;
  };
  Scoring scoring;
  scoring.all = score_all;
  scoring.visited = [&](const std::vector<language::ScoredDescriptor>& d, const std::vector<Observation>& visited) {
    return visited_among(score_all(d), visited);
  };
  scoring.verdict.field = field_of;
  scoring.verdict.caster = [this]() -> const visibility::RayCaster& { return scorer_->caster(); };
  return recall_with(scene_, memory, query, options, progress, scoring);
}

std::vector<execution::Pose2D> recorded_path(const ImageMemory& memory, std::optional<double> at) {
  std::vector<execution::Pose2D> path;
  for (const auto& p : memory.track(at)) path.push_back(p.pose);
  if (!path.empty()) return path;
  // No track (a caller's records only): the poses of the records.
  std::vector<Observation> all = memory.all();
  std::stable_sort(all.begin(), all.end(), [](const Observation& a, const Observation& b) { return a.time < b.time; });
  for (const auto& o : all)
    if (!at || o.time <= *at) path.push_back(o.pose);
  return path;
}

std::string to_text(const RecallResult& r) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  out << answer_line(r) << "\n";
  out << "status: " << to_string(r.status) << ": " << r.message << "\n";
  if (!r.descriptors.empty())
    out << "descriptor: location " << r.descriptors.front().location << ", target " << r.descriptors.front().target
        << " (P = " << r.descriptors.front().score << ")\n";
  out << "visited viewpoints: " << r.visited.size() << "\n";
  const auto score = [](double v) {
    std::ostringstream s;
    s << std::setprecision(4) << v;  // scores are small: significant digits, not decimals
    return s.str();
  };
  if (r.observation && r.best)
    out << "best visited viewpoint " << r.best->viewpoint_id << " at (" << r.best->x << ", " << r.best->y << ", "
        << r.best->theta << ") score " << score(r.best->score) << ", image taken " << iso8601(r.observation->time)
        << "\n";
  if (r.would_go)
    out << "would drive to viewpoint " << r.would_go->viewpoint_id << " at (" << r.would_go->x << ", " << r.would_go->y
        << ", " << r.would_go->theta << ") score " << score(r.would_go->score) << "\n";
  if (r.status == RecallStatus::NotVisible && !r.would_see.empty()) {
    out << "viewpoints that would see it:";
    for (const auto& v : r.would_see) out << " " << v.viewpoint_id << " (score " << score(v.score) << ")";
    out << "\n";
  }
  out << "time: memory " << r.timing.memory_s << " s, score " << r.timing.score_s << " s, would-go "
      << r.timing.would_go_s << " s, total " << r.timing.total_s << " s\n";
  return out.str();
}

}  // namespace qaview::memory
