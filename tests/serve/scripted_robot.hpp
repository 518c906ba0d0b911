#pragma once
// A robot for the serve tests that answers in milliseconds: a few executor events `step` apart
// and an image; a question containing "hold" drives until it is cancelled (bounded: 30 s).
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
    render::Image image(image_width, image_height);
    for (int y = 0; y < image_height; ++y)
      for (int x = 0; x < image_width; ++x)
        image.set(x, y,
                  render::Rgb{static_cast<std::uint8_t>(255 * x / image_width),
                              static_cast<std::uint8_t>(255 * y / image_height), 160});
    r.image = execution::CameraImage{std::move(image), Eigen::Isometry3d::Identity(), 4.5};
    return r;
  }
};

}  // namespace qaview::test
