#pragma once
// A robot for the serve tests that answers in milliseconds: a few executor events `step` apart
// and an image; a question containing "hold" drives until it is cancelled (bounded: 30 s). With
// `look`, it answers as a robot with a detector: two evidence images, the second decisive.
#include <atomic>
#include <chrono>
#include <thread>

#include "qaview/execution/executor.hpp"
#include "qaview/pipeline/answer.hpp"

namespace qaview::test {

/// A robot that reports a few events `step` apart and answers with a 6 x 4 image; a question
/// containing "hold" drives until it is cancelled (bounded: 30 s).
struct ScriptedRobot {
  std::chrono::milliseconds step{10};
  std::atomic<int> runs{0};
  int image_width = 6, image_height = 4;  ///< the answer image: a gradient of this size
  /// Look until sure: verdict yes, P(present) 1, two evidence images (viewpoints 5 and 7, the
  /// second with a `person` detection in the middle of the image, decisive).
  bool look = false;

  render::Image gradient(std::uint8_t blue) const {
    render::Image image(image_width, image_height);
    for (int y = 0; y < image_height; ++y)
      for (int x = 0; x < image_width; ++x)
        image.set(x, y,
                  render::Rgb{static_cast<std::uint8_t>(255 * x / image_width),
                              static_cast<std::uint8_t>(255 * y / image_height), blue});
    return image;
  }

  void add_verdict(execution::ExecutorResult& r) const {
    using execution::Verdict;
    execution::VerdictReport& v = r.verdict;
    v.verdict = Verdict::Yes;
    v.p_present = 1;
    v.prior = 0.5;
    v.target = "person";
    v.reason = "person detected in the location (image 2 of 2)";
    execution::Evidence first;
    first.image = execution::CameraImage{gradient(60), Eigen::Isometry3d::Identity(), 2.5};
    first.viewpoint_id = 5;
    first.pose = {3, 1, 0.5};
    first.time_s = 2.5;
    first.field_mass = 0.4;
    execution::Evidence second = first;
    second.image = *r.image;
    second.viewpoint_id = 7;
    second.pose = {4.5, 1, 0};
    second.time_s = 4.5;
    second.field_mass = 0.7;
    second.detections.push_back(
        {"person", {image_width / 3, image_height / 4, 2 * image_width / 3, 3 * image_height / 4}, {}, 0.9});
    v.evidence = {std::move(first), std::move(second)};
    v.decisive = 1;
    v.mass_seen = 0.8;
    r.message = v.reason;
  }

  int moves = 0;  ///< Moved events sent after the goal (none: the other tests count 8 events)

  execution::ExecutorResult operator()(const base::Query& q, const execution::EventCallback& on_event,
                                       const std::atomic<bool>* cancel) {
    ++runs;
    using execution::EventKind;
    execution::ExecutorResult r;
    r.question = q.question;
    visibility::ViewpointScore v;
    v.viewpoint_id = 7;
    v.x = 2;
    v.y = 3;
    v.score = 0.5;
    auto emit = [&](EventKind kind, double t) {
      execution::ExecutorEvent e;
      e.kind = kind;
      e.time = t;
      e.pose = execution::Pose2D{t, 1, 0};
      e.viewpoint = v;
      on_event(e);
      std::this_thread::sleep_for(step);
    };
    emit(EventKind::Started, 0);
    emit(EventKind::GoalSent, 0.1);
    for (int i = 0; i < moves; ++i) {  // the robot's movement between frames (no wait)
      execution::ExecutorEvent e;
      e.kind = EventKind::Moved;
      e.time = 0.1 + 0.1 * i;
      e.pose = execution::Pose2D{0.1 * i, 1, 0};
      on_event(e);
    }
    const bool hold = q.question.find("hold") != std::string::npos;
    for (int i = 0; hold ? i < 3000 : i < 3; ++i) {
      if (cancel && *cancel) {
        r.status = execution::ExecutorStatus::Cancelled;
        r.message = "cancelled";
        emit(EventKind::Finished, 1);
        return r;
      }
      emit(EventKind::FrameIntegrated, 0.2 + i);
    }
    emit(EventKind::Arrived, 4);
    emit(EventKind::ImageCaptured, 4.5);
    emit(EventKind::Finished, 4.5);
    r.status = execution::ExecutorStatus::Answered;
    r.message = "answered";
    r.final_viewpoint = v;
    if (q.parse) r.descriptors = q.parse->descriptors;
    r.image = execution::CameraImage{gradient(160), Eigen::Isometry3d::Identity(), 4.5};
    if (look) add_verdict(r);
    return r;
  }
};

}  // namespace qaview::test
