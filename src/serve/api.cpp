#include "qaview/serve/api.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <mutex>
#include <random>

#include <nlohmann/json.hpp>

#include "core/detail/json_input.hpp"
#include "qaview/core/error.hpp"
#include "qaview/render/image.hpp"
#include "qaview/render/map_render.hpp"
#include "qaview/visibility/score_figure.hpp"
#include "serve/api_json.hpp"
#include "serve/rate_limiter.hpp"

namespace qaview::serve {

using nlohmann::json;

Validation ApiOptions::validate() const {
  if (max_body_bytes < 64)
    return invalid("max_body_bytes", "must be >= 64 (got " + std::to_string(max_body_bytes) + ")");
  if (max_question_bytes < 1) return invalid("max_question_bytes", "must be >= 1 (got 0)");
  if (retry_after_s < 1) return invalid("retry_after_s", "must be >= 1 (got " + std::to_string(retry_after_s) + ")");
  if (map_max_pixels < 100)
    return invalid("map_max_pixels", "must be >= 100 (got " + std::to_string(map_max_pixels) + ")");
  if (!(rate_burst >= 1)) return invalid("rate_burst", "must be >= 1 (got " + std::to_string(rate_burst) + ")");
  if (std::isnan(rate_per_minute)) return invalid("rate_per_minute", "must be a number");
  if (const std::string p = parser.validate(); !p.empty()) return invalid("parser", p);
  return std::nullopt;
}

std::string question_json(const Question& question, std::size_t position) {
  return detail::question_object(question, position).dump();
}

namespace {

ApiResponse json_response(int status, const json& body) {
  ApiResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);  // never throws on bad UTF-8
  return r;
}

ApiResponse error_response(int status, const std::string& message) {
  return json_response(status, json{{"error", message}});
}

ApiResponse png_response(const PngBytes& png) {
  ApiResponse r;
  r.content_type = "image/png";
  r.body.assign(png->begin(), png->end());
  return r;
}

ApiResponse method_not_allowed(const std::string& allow) {
  ApiResponse r = error_response(405, "method not allowed; this path takes " + allow);
  r.allow = allow;
  return r;
}

/// Equal strings, in a time that does not tell how much of them matched.
bool same_secret(const std::string& a, const std::string& b) {
  if (b.empty()) return false;
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % b.size()]);
  return diff == 0;
}

/// A session as clients send it: 32 lowercase hex digits.
bool valid_session(const std::string& s) {
  return s.size() == 32 && s.find_first_not_of("0123456789abcdef") == std::string::npos;
}

/// A new session: 128 random bits (the system's random device) as 32 hex digits.
std::string new_session_key() {
  std::random_device device;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (int i = 0; i < 4; ++i) {
    const std::uint32_t v = device();
    for (int k = 0; k < 8; ++k) out.push_back(kHex[(v >> (4 * k)) & 0xf]);
  }
  return out;
}

/// Splits `/api/questions/12/image.png` into its segments after `/api/`.
std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < path.size()) {
    while (i < path.size() && path[i] == '/') ++i;
    const std::size_t j = path.find('/', i);
    const std::size_t end = j == std::string::npos ? path.size() : j;
    if (end > i) out.push_back(path.substr(i, end - i));
    i = end;
  }
  return out;
}

std::optional<std::uint64_t> parse_id(const std::string& s) {
  std::uint64_t id = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), id);
  if (ec != std::errc{} || end != s.data() + s.size() || id == 0) return std::nullopt;
  return id;
}

/// A decimal index ("0", "12"; no sign, no leading zeros but "0").
std::optional<std::size_t> parse_index(const std::string& s) {
  std::size_t i = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec != std::errc{} || end != s.data() + s.size() || s.empty() || (s.size() > 1 && s[0] == '0'))
    return std::nullopt;
  return i;
}

/// A question people can ask instead, for one descriptor of a several-locations parse.
json alternative(const world::SemanticMap* semantics, const language::ScoredDescriptor& d) {
  std::string name = d.location;
  if (semantics)
    if (const auto* l = semantics->find_location(d.location); l && !l->names.empty()) name = l->names.front();
  std::string text;
  if (d.target == "person")
    text = "Is there anyone in the " + name + "?";
  else if (d.target == "any")
    text = "What does the " + name + " look like?";
  else
    text = "Is there a " + d.target + " in the " + name + "?";
  return json{{"text", text}, {"descriptor", {{"location", d.location}, {"target", d.target}}}};
}

}  // namespace

struct Api::Impl {
  const base::Scene& scene;
  QuestionQueue& queue;
  ApiOptions options;
  session::PastAnswers past;
  std::optional<language::QuestionParser> parser;
  mutable detail::RateLimiter limiter;

  mutable std::mutex mutex;  // guards the live state and the map cache below
  execution::Pose2D pose;
  std::uint64_t question = 0;
  std::optional<visibility::ViewpointScore> best;
  visibility::ScoreResult scores;
  std::uint64_t version = 1;
  mutable std::uint64_t cached_version = 0;
  mutable PngBytes cached_map;

  Impl(const base::Scene& s, QuestionQueue& q, execution::Pose2D start, ApiOptions o, session::PastAnswers p)
      : scene(s),
        queue(q),
        options(std::move(o)),
        past(std::move(p)),
        limiter(options.rate_per_minute, options.rate_burst),
        pose(start) {
    if (scene.world) parser.emplace(scene.world->knowledge, options.parser);
  }

  ApiResponse route(const ApiRequest& request) const;
  std::optional<ApiResponse> refuse_token(const ApiRequest& request) const;
  bool is_operator(const ApiRequest& request) const { return same_secret(request.token, options.token); }
  bool sees(const Question& q, const ApiRequest& request) const {
    return is_operator(request) || (valid_session(request.session) && same_secret(request.session, q.owner));
  }
  /// The session a submission is kept under: the client's, or a new one (set in `response`).
  std::string owner_of(const ApiRequest& request, std::string& issued) const {
    if (valid_session(request.session)) return request.session;
    issued = new_session_key();
    return issued;
  }
  std::optional<ApiResponse> refuse_change(const ApiRequest& request) const;
  ApiResponse submit(const ApiRequest& request) const;
  ApiResponse submit_past(Question question) const;
  ApiResponse question_route(const std::vector<std::string>& parts, const ApiRequest& request) const;
  ApiResponse evidence_png(std::uint64_t id, const std::vector<std::string>& parts, const ApiRequest& request) const;
  ApiResponse robot(const ApiRequest& request) const;
  ApiResponse map_png() const;
};

/// Submitting and cancelling without the token this server needs: 401.
std::optional<ApiResponse> Api::Impl::refuse_token(const ApiRequest& request) const {
  if (options.token.empty() || (request.method != "POST" && request.method != "DELETE")) return std::nullopt;
  if (is_operator(request)) return std::nullopt;
  return error_response(401, request.token.empty()
                                 ? "this server needs a token to submit or cancel: send 'Authorization: Bearer <token>'"
                                 : "wrong token");
}

/// Submitting and cancelling: the rate limit (429), then the token (401).
std::optional<ApiResponse> Api::Impl::refuse_change(const ApiRequest& request) const {
  if (request.checked_before_body || (request.method != "POST" && request.method != "DELETE")) return std::nullopt;
  if (const int wait = limiter.take(request.client); wait > 0) {
    ApiResponse r = error_response(
        429, "too many requests from " + request.client + "; try again in " + std::to_string(wait) + " s");
    r.retry_after_s = wait;
    return r;
  }
  return refuse_token(request);
}

ApiResponse Api::Impl::route(const ApiRequest& request) const {
  if (auto refused = refuse_change(request)) return *refused;
  const auto parts = segments(request.path);
  if (parts.size() < 2 || parts[0] != "api") return error_response(404, "no such path: " + request.path);
  const std::string& what = parts[1];
  if (what == "questions") {
    if (parts.size() == 2) {
      if (request.method == "POST") return submit(request);
      if (request.method != "GET") return method_not_allowed("GET, POST");
      json list = json::array();
      const std::size_t limit = std::clamp<std::size_t>(request.limit, 1, 500);
      for (const Question& q : queue.recent(queue.options().max_kept)) {  // the client's own, newest first
        if (list.size() >= limit) break;
        if (sees(q, request)) list.push_back(detail::question_object(q, queue.position(q.id)));
      }
      return json_response(200, json{{"questions", std::move(list)}});
    }
    return question_route(parts, request);
  }
  if (parts.size() == 2 && what == "robot") return request.method == "GET" ? robot(request) : method_not_allowed("GET");
  if (parts.size() == 2 && what == "map.png") return request.method == "GET" ? map_png() : method_not_allowed("GET");
  return error_response(404, "no such path: " + request.path);
}

ApiResponse Api::Impl::submit(const ApiRequest& request) const {
  if (request.body.size() > options.max_body_bytes)
    return error_response(413, "the request body has " + std::to_string(request.body.size()) +
                                   " bytes, more than the " + std::to_string(options.max_body_bytes) + " allowed");
  json body;
  try {
    body = qaview::detail::parse_json(request.body, "the request body");
  } catch (const FormatError& e) {  // a syntax error, or nested or long beyond detail::JsonLimits
    return error_response(400, std::string("the body is not valid JSON (UTF-8): ") + e.what());
  }
  if (!body.is_object()) return error_response(400, "the body must be a JSON object {\"text\": \"...\"}");
  Question q;
  if (body.contains("asker")) {
    if (!body["asker"].is_string()) return error_response(400, "'asker' must be a string");
    q.query.asker = body["asker"].get<std::string>();
    if (q.query.asker.size() > options.max_question_bytes)
      return error_response(413, "'asker' is longer than " + std::to_string(options.max_question_bytes) + " bytes");
  }
  if (body.contains("text")) {
    if (!body["text"].is_string()) return error_response(400, "'text' must be a string");
    q.query.question = body["text"].get<std::string>();
    if (q.query.question.size() > options.max_question_bytes)
      return error_response(413, "the question has " + std::to_string(q.query.question.size()) +
                                     " bytes, more than the " + std::to_string(options.max_question_bytes) +
                                     " allowed");
    if (q.query.question.find_first_not_of(" \t\r\n") == std::string::npos)
      return error_response(400, "'text' is empty");
    if (!parser) return error_response(422, "this server has no knowledge base: submit a descriptor instead");
    const language::ParseResult parse = parser->parse(q.query.question, q.query.asker);
    if (!parse.valid) {
      json alternatives = json::array();
      if (parse.verdict == language::Verdict::SeveralLocations)
        for (const auto& d : parse.descriptors)
          alternatives.push_back(alternative(scene.world ? &scene.world->semantics : nullptr, d));
      return json_response(422, json{{"error", "not a question one viewpoint can answer: " + parse.reason},
                                     {"verdict", std::string(language::to_string(parse.verdict))},
                                     {"reason", parse.reason},
                                     {"asker_error", parse.asker_error},
                                     {"questions", std::move(alternatives)}});
    }
    q.descriptors = parse.descriptors;
    const bool past_tense = parse.retrospective();
    q.query.parse = parse;  // the one parse, with the asker: the worker and the memory use it
    if (past_tense) {
      std::string issued;
      q.owner = owner_of(request, issued);
      ApiResponse r = submit_past(std::move(q));
      r.new_session = issued;
      return r;
    }
  } else if (body.contains("descriptor")) {
    const json& d = body["descriptor"];
    if (!d.is_object() || !d.contains("location") || !d["location"].is_string() ||
        (d.contains("target") && !d["target"].is_string()))
      return error_response(400, "'descriptor' must be {\"location\": \"...\", \"target\": \"...\"}");
    world::Descriptor z{d["location"].get<std::string>(), d.value("target", std::string("any"))};
    if (scene.world && !scene.world->semantics.find_location(z.location))
      return error_response(422, "no location '" + z.location + "' in the semantic map");
    q.descriptors.push_back(language::ScoredDescriptor{z.location, z.target, 1.0, 2.0});
    q.query.descriptor = std::move(z);
  } else {
    return error_response(400, "the body needs 'text' (a question) or 'descriptor'");
  }
  std::string issued;
  q.owner = owner_of(request, issued);
  const auto id = queue.submit(std::move(q));
  if (!id) {
    ApiResponse r = error_response(503, "the robot's queue is full (" + std::to_string(queue.options().max_waiting) +
                                            " questions waiting); try again later");
    r.retry_after_s = options.retry_after_s;
    return r;
  }
  const auto position = queue.position(*id);
  ApiResponse accepted = json_response(
      202,
      json{
          {"id", *id}, {"status", "queued"}, {"position", position}, {"url", "/api/questions/" + std::to_string(*id)}});
  accepted.new_session = issued;
  return accepted;
}

ApiResponse Api::Impl::submit_past(Question q) const {
  q.from_memory = true;
  if (!past) {
    q.status = QuestionStatus::NoMemory;
    q.reason =
        "no memory: this server keeps no record of what the robot saw, so past-tense questions cannot be "
        "answered";
  } else {
    try {
      if (auto a = past(q.query); a && !a->answered) {
        q.status = QuestionStatus::Failed;
        q.reason = a->message;
      } else if (a) {
        q.status = QuestionStatus::Answered;
        q.reason = a->message;
        q.best = a->viewpoint;
        if (a->image) {
          q.image = std::make_shared<const std::vector<std::uint8_t>>(render::encode_png(a->image->image));
          q.image_stamp = a->image->stamp;
        }
      } else {
        q.status = QuestionStatus::Failed;
        q.reason = "the memory holds nothing that answers it";
      }
    } catch (const std::exception& e) {
      q.status = QuestionStatus::Failed;
      q.reason = std::string("the memory failed: ") + e.what();
    }
  }
  const auto id = queue.record_final(std::move(q));
  const auto stored = queue.get(id, false);
  return json_response(200, stored ? detail::question_object(*stored, 0) : json{{"id", id}});
}

ApiResponse Api::Impl::question_route(const std::vector<std::string>& parts, const ApiRequest& request) const {
  const auto id = parse_id(parts[2]);
  if (!id || parts.size() > 5) return error_response(404, "no such question: " + request.path);
  // Another client's question is as good as none (its id says nothing else).
  if (const auto q = queue.get(*id, false); q && !sees(*q, request))
    return error_response(404, "no question " + parts[2] + " of yours (questions are seen by who asked them)");
  if (parts.size() == 5) return evidence_png(*id, parts, request);
  if (parts.size() == 3) {
    if (request.method == "DELETE") {
      switch (queue.cancel(*id)) {
        case CancelOutcome::NotFound:
          return error_response(404, "no question " + parts[2]);
        case CancelOutcome::AlreadyFinished:
          return error_response(409, "question " + parts[2] + " has ended already");
        case CancelOutcome::Cancelled:
          return json_response(200, json{{"id", *id}, {"status", "cancelled"}});
        case CancelOutcome::Cancelling:
          return json_response(202, json{{"id", *id}, {"status", "driving"}, {"cancelling", true}});
      }
    }
    if (request.method != "GET") return method_not_allowed("GET, DELETE");
    const auto q = queue.get(*id, false);
    if (!q) return error_response(404, "no question " + parts[2]);
    return json_response(200, detail::question_object(*q, queue.position(*id)));
  }
  const std::string& file = parts[3];
  if (file == "events")  // streamed by the server (Server), not by these handlers
    return request.method == "GET" ? error_response(404, "the event stream is served by serve::Server")
                                   : method_not_allowed("GET");
  if (file != "image.png" && file != "figure.png") return error_response(404, "no such path: " + request.path);
  if (request.method != "GET") return method_not_allowed("GET");
  const auto q = queue.get(*id, false);
  if (!q) return error_response(404, "no question " + parts[2]);
  const PngBytes& png = file == "image.png" ? q->image : q->figure;
  if (!png) return error_response(404, "question " + parts[2] + " has no " + file + " (yet)");
  return png_response(png);
}

/// GET /api/questions/{id}/evidence/{index}.png: one evidence picture (with its boxes).
ApiResponse Api::Impl::evidence_png(std::uint64_t id, const std::vector<std::string>& parts,
                                    const ApiRequest& request) const {
  const std::string& file = parts[4];
  const auto parsed = file.size() > 4 && file.ends_with(".png") ? parse_index(file.substr(0, file.size() - 4))
                                                                : std::optional<std::size_t>();
  if (parts[3] != "evidence" || !parsed) return error_response(404, "no such path: " + request.path);
  if (request.method != "GET") return method_not_allowed("GET");
  const std::size_t index = *parsed;
  const auto q = queue.get(id, false);
  if (!q) return error_response(404, "no question " + parts[2]);
  const std::size_t n = q->verdict ? q->verdict->evidence.size() : 0;
  if (index >= n)
    return error_response(404, "question " + parts[2] + " has " + std::to_string(n) + " evidence image" +
                                   (n == 1 ? "" : "s") + " (yet): no index " + std::to_string(index));
  const PngBytes& png = q->verdict->evidence[index].image;
  if (!png) return error_response(404, "the picture of evidence " + std::to_string(index) + " was not kept");
  return png_response(png);
}

ApiResponse Api::Impl::robot(const ApiRequest& request) const {
  std::lock_guard lock(mutex);
  json task = nullptr;
  bool driving = false;
  if (question != 0)
    if (const auto q = queue.get(question, false); q && q->status == QuestionStatus::Driving) {
      driving = true;
      if (sees(*q, request))  // which question, to its client only
        task = json{{"id", q->id}, {"text", q->query.question}, {"url", "/api/questions/" + std::to_string(q->id)}};
    }
  return json_response(200, json{{"pose", detail::pose_object(pose)},
                                 {"status", driving ? "driving" : "idle"},
                                 {"question", task},
                                 {"best", best ? detail::viewpoint_object(*best) : json(nullptr)},
                                 {"waiting", queue.waiting()},
                                 {"token_required", !options.token.empty()},
                                 {"memory", static_cast<bool>(past)},
                                 {"storage_error", queue.store_error()}});
}

namespace {

/// The map with the last run's scores, the current v* and the robot (see GET /api/map.png).
render::Image map_picture(const base::Scene& scene, int max_pixels, const execution::Pose2D& pose,
                          const std::optional<visibility::ViewpointScore>& best,
                          const visibility::ScoreResult& scores) {
  const auto& map = scene.map;
  const int longest = static_cast<int>(std::max(map.width(), map.height()));
  const int scale = std::max(1, max_pixels / std::max(1, longest));
  // The semantic map until there are scores; then the score figure (its region-free arrows).
  render::MapFigure figure(map, scale, scores.ranked.empty() && scene.world ? &scene.world->semantics : nullptr);
  if (!scores.ranked.empty()) visibility::draw_scores(figure.image, figure.view, scores, scene.camera);
  const double ppm = figure.view.pixels_per_metre();
  if (best)  // the current v*: a red disc and its heading
    render::draw_pose(figure.image, figure.view, {best->x, best->y}, best->theta,
                      {{230, 0, 0}, std::max(3.0, 0.25 * ppm), std::max(8.0, 0.8 * ppm), 2});
  // The robot: a blue disc of its radius with its heading.
  render::draw_pose(figure.image, figure.view, {pose.x, pose.y}, pose.theta,
                    {{20, 60, 220}, std::max(3.0, scene.robot.radius_m * ppm), std::max(8.0, 0.9 * ppm), 2});
  return std::move(figure.image);
}

}  // namespace

ApiResponse Api::Impl::map_png() const {
  std::unique_lock lock(mutex);
  if (cached_map && cached_version == version) return png_response(cached_map);
  // Render outside the lock (the worker reports poses meanwhile) from a copy of the live state.
  const std::uint64_t v = version;
  const execution::Pose2D p = pose;
  const auto b = best;
  const visibility::ScoreResult s = scores;
  lock.unlock();
  auto png = std::make_shared<const std::vector<std::uint8_t>>(
      render::encode_png(map_picture(scene, options.map_max_pixels, p, b, s)));
  lock.lock();
  if (v >= cached_version) {
    cached_map = png;
    cached_version = v;
  }
  return png_response(png);
}

Api::Api(const base::Scene& scene, QuestionQueue& queue, execution::Pose2D start, ApiOptions options,
         session::PastAnswers past) {
  throw_if_invalid(options.validate(), "ApiOptions");
  impl_ = std::make_unique<Impl>(scene, queue, start, std::move(options), std::move(past));
}

Api::~Api() = default;

ApiResponse Api::handle(const ApiRequest& request) const noexcept {
  try {
    return impl_->route(request);
  } catch (const std::exception& e) {
    return error_response(500, std::string("internal error: ") + e.what());
  } catch (...) {
    return error_response(500, "internal error");
  }
}

std::optional<ApiResponse> Api::refuse_before_body(const ApiRequest& head,
                                                   std::optional<std::uint64_t> content_length) const noexcept {
  try {
    ApiRequest counted = head;
    counted.checked_before_body = false;
    if (auto refused = impl_->refuse_change(counted)) return refused;
    if (head.method == "POST" && content_length && *content_length > impl_->options.max_body_bytes)
      return error_response(413, "the request body has " + std::to_string(*content_length) + " bytes, more than the " +
                                     std::to_string(impl_->options.max_body_bytes) + " allowed");
    return std::nullopt;
  } catch (const std::exception& e) {
    return error_response(500, std::string("internal error: ") + e.what());
  }
}

bool Api::can_see(std::uint64_t id, const ApiRequest& request) const noexcept {
  try {
    const auto q = impl_->queue.get(id, false);
    return q && impl_->sees(*q, request);
  } catch (const std::exception&) {
    return false;
  }
}

void Api::robot_at(const execution::Pose2D& pose, std::uint64_t question) {
  std::lock_guard lock(impl_->mutex);
  if (pose == impl_->pose && question == impl_->question) return;
  impl_->pose = pose;
  impl_->question = question;
  if (question == 0) impl_->best.reset();
  ++impl_->version;
}

void Api::best_changed(const std::optional<visibility::ViewpointScore>& best) {
  std::lock_guard lock(impl_->mutex);
  impl_->best = best;
  ++impl_->version;
}

void Api::scores_changed(visibility::ScoreResult scores) {
  std::lock_guard lock(impl_->mutex);
  impl_->scores = std::move(scores);
  ++impl_->version;
}

const ApiOptions& Api::options() const noexcept {
  return impl_->options;
}

}  // namespace qaview::serve
