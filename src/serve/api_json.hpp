#pragma once
// The JSON objects of the API (private to serve): questions, poses, viewpoints, executor events.
#include <nlohmann/json.hpp>

#include "qaview/execution/executor.hpp"
#include "qaview/serve/question_queue.hpp"

namespace qaview::serve::detail {

nlohmann::json pose_object(const execution::Pose2D& pose);
nlohmann::json viewpoint_object(const visibility::ViewpointScore& v);
/// GET /api/questions/{id}: every member is listed in docs/design/serve.md.
nlohmann::json question_object(const Question& q, std::size_t position);
/// One executor event as a Server-Sent Event's data (`kind`, `time`, `pose`, `viewpoint`,
/// `message`, and for frames `frame` with what it changed).
nlohmann::json event_object(const execution::ExecutorEvent& e);

/// A question without its images as it is stored (QuestionStore's `record`), and back. The
/// reader throws nlohmann::json::exception or InvalidArgument for a record it cannot read.
nlohmann::json question_record(const Question& q);
Question question_from_record(const nlohmann::json& record);

}  // namespace qaview::serve::detail
