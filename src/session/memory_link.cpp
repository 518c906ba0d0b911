#include "qaview/session/memory_link.hpp"

#include <mutex>
#include <optional>

#include "qaview/memory/image_memory.hpp"
#include "qaview/memory/recall.hpp"

namespace qaview::session {

struct MemoryLink::Impl {
  Session& session;
  std::filesystem::path path;
  memory::MapIdentity map;  // hashes every cell of the map: computed once
  memory::ImageMemory writer;
  execution::Robot robot;
  memory::Recorder recorder;
  std::mutex recall_mutex;  // the Recaller keeps the fields it computed
  memory::Recaller recaller;

  Impl(Session& s, const std::filesystem::path& p, memory::RecorderOptions o, bool index, const Progress& progress)
      : session(s),
        path(p),
        map(memory::map_identity(s.scene())),
        writer(memory::ImageMemory::open_writer(p, map)),
        robot(s.robot()),
        recorder(writer, s.scene().topomap.viewpoints(), robot.camera, std::move(o)),
        recaller(s.scene(), {}, index, progress) {}

  std::optional<RecallAnswer> answer(const base::Query& query) {
    const memory::ImageMemory reader = memory::ImageMemory::open_reader(path, map.hash);
    const std::lock_guard lock(recall_mutex);
    const memory::RecallResult r = recaller.recall(reader, query);
    RecallAnswer a;
    a.answered = r.answered();
    a.message = r.message;
    if (!r.answered()) return a;
    a.viewpoint = r.best;
    a.message += " (image taken " + memory::iso8601(r.observation->time) + ")";
    execution::CameraImage image;
    image.image = *r.image;
    image.stamp = r.observation->robot_stamp;
    a.image = std::move(image);
    return a;
  }
};

MemoryLink::MemoryLink(Session& session, const std::filesystem::path& path, memory::RecorderOptions recorder,
                       bool recall_index, const Progress& progress)
    : impl_(std::make_unique<Impl>(session, path, std::move(recorder), recall_index, progress)) {}

MemoryLink::~MemoryLink() = default;

AskFunction MemoryLink::ask() {
  Impl* m = impl_.get();
  return [m](const base::Query& query, const execution::EventCallback& on_event, const std::atomic<bool>* cancel) {
    return m->session.ask(query, m->recorder.events(on_event), cancel);
  };
}

PastAnswers MemoryLink::past() {
  Impl* m = impl_.get();
  return [m](const base::Query& query) { return m->answer(query); };
}

memory::RecorderStats MemoryLink::recorder_stats() const {
  return impl_->recorder.stats();
}

}  // namespace qaview::session
