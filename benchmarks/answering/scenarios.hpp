#pragma once
// The scenarios of Experiment I on the example building: the paper's five questions, each over
// ground-truth worlds from the generator's seed with the true answer forced to alternate yes / no,
// from the reception and from random reachable places. Shared by bench_answering and the CI test.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "qaview/experiment/trial.hpp"

namespace qaview::experiment::bench {

/// One question of the experiment.
struct Question {
  std::string id;            ///< `Q1` ... `Q7`
  std::string text;          ///< as asked (Q1: of the run's person)
  world::Descriptor judged;  ///< what the judge weighs
};

/// One scenario: a question in one written world.
struct Scenario {
  Question question;
  int index = 0;                     ///< run number within the question
  std::uint64_t seed = 0;            ///< the generator's seed of the world
  std::string start;                 ///< `reception` or `random`
  std::vector<std::string> changes;  ///< facts forced on the generated truth, for people
  /// Where the truth differs from the prior at the location asked about: its doors closed, blinds
  /// down on its windows, objects the prior does not know there (the whiteboard), a visitor in
  /// its doorway. Empty: the prior is right about everything near the target.
  std::vector<std::string> differs;
  Trial trial;
};

/// The questions' ids in order: the paper's five (Q1-Q5) and two where no single accessible
/// viewpoint sees the whole field (Q6 food on the kitchen's counter or table, Q7 a person at
/// either end of the conference table).
std::vector<std::string> question_ids();
/// True for Q6 and Q7.
bool multi_view(const std::string& id);

/// Writes scenario worlds into `dir` (one folder per run, one shared topomap.json). Run i of a
/// question has truth "yes" when i is even; runs with i % 4 in {2, 3} start at a random
/// reachable place (seeded by the world's seed), the others at the reception. Seeds start at
/// `first_seed`.
class ScenarioMaker {
public:
  ScenarioMaker(std::filesystem::path dir, std::uint64_t first_seed);
  ~ScenarioMaker();
  /// Writes the world of run `index` of question `id` (of question_ids()) and returns it. Safe to
  /// call from several threads at once (each run has its own folder).
  Scenario make(const std::string& id, int index);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qaview::experiment::bench
