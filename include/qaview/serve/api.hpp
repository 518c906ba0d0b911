#pragma once
/// @file
/// The server's JSON API as plain functions of a request: the routes of docs/design/serve.md
/// except the event stream (which serve::Server streams itself from QuestionQueue::events_since).
/// Independent of any HTTP library, so the handlers are tested without sockets. Thread-safe:
/// handle() is called from every HTTP thread at once; the worker thread reports the robot's pose
/// and the last run's scores through robot_at() / scores_changed(). Never touches the robot.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "qaview/base/scene.hpp"
#include "qaview/core/validation.hpp"
#include "qaview/execution/robot.hpp"
#include "qaview/serve/question_queue.hpp"
#include "qaview/session/hooks.hpp"
#include "qaview/visibility/viewpoint_scorer.hpp"

namespace qaview::serve {

/// One request, as the HTTP layer hands it over.
struct ApiRequest {
  std::string method;  ///< `GET`, `POST`, `DELETE`, …
  std::string path;    ///< without the query string, e.g. `/api/questions/3`
  std::string body;
  std::size_t limit = 50;  ///< `?limit=` of GET /api/questions
  std::string client;      ///< who sends it (the remote address), for the rate limit
  std::string token;       ///< the `Authorization: Bearer …` token sent, empty: none
  /// The client's session (the `qaview_session` cookie; 32 lowercase hex digits, anything else
  /// is no session): it sees and cancels the questions it submitted.
  std::string session;
  /// Api::refuse_before_body() let this request's head through: the rate limit and the token
  /// are not applied again.
  bool checked_before_body = false;
};

/// One response.
struct ApiResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  int retry_after_s = 0;  ///< > 0: send a Retry-After header (503 queue full, 429 rate limit)
  std::string allow;      ///< the methods a path takes (405)
  /// Not empty: a session issued to a client that submitted without one (the HTTP layer sets
  /// it as the `qaview_session` cookie, HttpOnly, SameSite=Strict).
  std::string new_session;
};

/// Bounds and details of the API.
struct ApiOptions {
  std::size_t max_body_bytes = 16 * 1024;  ///< larger request bodies get 413, bytes, >= 64
  std::size_t max_question_bytes = 500;    ///< longer questions or askers get 413, bytes, >= 1
  int retry_after_s = 30;                  ///< the Retry-After of a 503 (queue full), seconds, >= 1
  int map_max_pixels = 900;                ///< GET /api/map.png: the longer side at most this, pixels, >= 100
  /// Submitting (POST) and cancelling (DELETE) need this token when not empty (401 otherwise),
  /// sent as `Authorization: Bearer <token>`. A request with it is the operator's: it sees and
  /// cancels every question, askers included. Without it a client sees only its own questions
  /// (its session, ApiRequest::session).
  std::string token;
  /// Submissions and cancellations a client (remote address) may make a minute (429 with
  /// Retry-After beyond), <= 0: no limit; `rate_burst` of them at once, >= 1.
  double rate_per_minute = 20;
  double rate_burst = 5;
  language::ParserOptions parser;  ///< parsing of submitted questions (once, with their asker)
  /// std::nullopt when valid, else the field at fault.
  Validation validate() const;
};

/// The routes. See the file comment.
class Api {
public:
  /// `scene` and `queue` must outlive the Api. `start` is the robot's pose before any question.
  /// Questions need the scene's world (its knowledge base); without one only descriptors are
  /// accepted. `past` answers past-tense questions; empty: they end `no_memory`. Throws
  /// InvalidArgument for invalid options.
  Api(const base::Scene& scene, QuestionQueue& queue, execution::Pose2D start, ApiOptions options = {},
      session::PastAnswers past = {});
  ~Api();
  Api(const Api&) = delete;
  Api& operator=(const Api&) = delete;

  /// Answers one request; never throws (an internal error is a 500 with its message).
  ApiResponse handle(const ApiRequest& request) const noexcept;
  /// What to answer a request from its head alone, before its body is read (so that nobody can
  /// make the server buffer a body it would refuse): for a POST or DELETE, 429 beyond the rate
  /// limit (this takes one of the client's tokens), 401 without the token this API needs, 413 for a POST whose declared
  /// `content_length` (bytes; std::nullopt: not declared, e.g. chunked) is beyond max_body_bytes. std::nullopt: read
  /// the body (at most max_body_bytes, the server refuses a longer one as soon as it passes the limit) and call
  /// handle(). `head.body` is ignored.
  std::optional<ApiResponse> refuse_before_body(const ApiRequest& head,
                                                std::optional<std::uint64_t> content_length) const noexcept;

  /// Whether `request`'s client may see question `id` (its session submitted it, or the
  /// operator's token); false for an unknown question.
  bool can_see(std::uint64_t id, const ApiRequest& request) const noexcept;

  /// The worker: the robot is at `pose` (working on `question`, 0 = idle).
  void robot_at(const execution::Pose2D& pose, std::uint64_t question);
  /// The worker: the current v* of the question being driven (shown on the map).
  void best_changed(const std::optional<visibility::ViewpointScore>& best);
  /// The worker: the final scores of the last run (shown on the map until the next run ends).
  void scores_changed(visibility::ScoreResult scores);

  const ApiOptions& options() const noexcept;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A question and its place in the queue as the JSON object of GET /api/questions/{id}.
std::string question_json(const Question& question, std::size_t position);

}  // namespace qaview::serve
