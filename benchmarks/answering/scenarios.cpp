#include "scenarios.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <mutex>
#include <random>

#include <nlohmann/json.hpp>

#include "building_generator.hpp"
#include "qaview/base/scene.hpp"
#include "qaview/core/error.hpp"
#include "qaview/session/session.hpp"
#include "qaview/sim/simulation.hpp"
#include "qaview/topology/topomap_io.hpp"
#include "qaview/world/geometry.hpp"
#include "qaview/world/knowledge_base.hpp"

namespace qaview::experiment::bench {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Staff {
  const char* name;
  const char* pronoun;
};
// People with offices that Q1 asks about, two runs (yes, no) each in turn.
const Staff kStaff[] = {{"Michael Chung", "his"},  {"Priya Raman", "her"},    {"Hiroshi Tanaka", "his"},
                        {"Katherine Wong", "her"}, {"Robert Fischer", "his"}, {"Maria Garcia", "her"}};

// The paper's Q3 / Q4 ask "Is the breakout area / conference room occupied?"; the parser reads
// those as the targets `occupied` / `empty`, which have no prior (the run fails with "no prior for
// target 'occupied'"), so they are asked as "Is there anyone in ...?".
// Where a visitor is put when a "yes" needs someone in a room nobody is in (the generator's
// seats: the robotics lab's benches, the conference table, the breakout sofa).
struct Room {
  const char* id;
  const char* location;
  const char* question;
  std::vector<Eigen::Vector2d> seats;
};
const Room kRooms[] = {
    {"Q2", "robotics_lab", "Is there anyone in the robotics lab?", {{2.2, 8.3}, {5.4, 8.3}, {8.6, 8.3}}},
    {"Q3", "breakout_area", "Is there anyone in the breakout area?", {{14.8, 12.8}}},
    {"Q4", "conference_room", "Is there anyone in the conference room?", {{3.5, 13.6}}},
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

bool present(const examples::Building& b, const std::string& person) {
  return std::any_of(b.truth.people_present.begin(), b.truth.people_present.end(),
                     [&](const auto& p) { return p.person == person; });
}

/// Forces the truth of a room question; returns what was changed.
std::vector<std::string> force_room(examples::Building& b, const Room& room, bool yes, std::uint64_t seed) {
  std::vector<std::string> changes;
  auto& people = b.truth.people_present;
  const auto in_room = [&](const examples::PersonPresence& p) { return p.location == room.location; };
  if (yes && std::none_of(people.begin(), people.end(), in_room)) {
    const auto& seat = room.seats[seed % room.seats.size()];
    people.push_back({"", room.location, seat, 1.7, ""});
    changes.push_back("a visitor added at (" + std::to_string(seat.x()).substr(0, 4) + ", " +
                      std::to_string(seat.y()).substr(0, 4) + ")");
  }
  if (!yes) {
    const auto n = std::erase_if(people, in_room);
    if (n) changes.push_back(std::to_string(n) + " people removed");
  }
  return changes;
}

/// Random places of the topological map in accessible locations, away from the true people and
/// objects, in the order a generator seeded by `seed` draws them (with repetitions), each with a
/// random heading; up to `count`.
std::vector<execution::Pose2D> random_starts(const base::Scene& scene, const examples::Building& b, std::uint64_t seed,
                                             std::size_t count) {
  std::vector<execution::Pose2D> candidates;
  for (const auto& s : session::default_starts(scene)) {
    const Eigen::Vector2d p(s.x, s.y);
    bool ok = false;
    for (const auto& l : b.semantics.locations)
      if (world::contains(l.area, p)) ok = l.accessible;
    for (const auto& person : b.truth.people_present)
      if ((person.center - p).norm() < 1.0) ok = false;
    // Nor next to a true object (the truth's furniture and additions the prior may not know).
    for (const auto& o : b.truth.objects)
      if (o.present && (o.center - p).norm() < 1.0) ok = false;
    if (ok) candidates.push_back(s);
  }
  std::vector<execution::Pose2D> out;
  if (candidates.empty()) return out;
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < count; ++i) {
    auto start = candidates[rng() % candidates.size()];
    start.theta = std::uniform_real_distribution<double>(-3.14159, 3.14159)(rng);
    out.push_back(start);
  }
  return out;
}

/// The first of `starts` where the simulated robot fits in the world's truth (a large true
/// obstacle can reach a place 1 m from its centre).
std::optional<execution::Pose2D> fitting_start(const base::Scene& scene, const fs::path& truth_file,
                                               const std::vector<execution::Pose2D>& starts) {
  const auto truth = std::make_shared<const sim::TrueWorld>(sim::TrueWorld::load(truth_file));
  const auto fits = sim::first_fitting_simulation(*scene.world, truth, starts,
                                                  sim::SimulationOptions::from_manifest(scene.world->manifest));
  if (!fits) return std::nullopt;
  return fits->navigator().pose();  // the start it was made at
}

}  // namespace

std::vector<std::string> question_ids() {
  return {"Q1", "Q2", "Q3", "Q4", "Q5", "Q6", "Q7"};
}

bool multi_view(const std::string& id) {
  return id == "Q6" || id == "Q7";
}

struct ScenarioMaker::Impl {
  fs::path dir;
  std::uint64_t first_seed = 1;
  world::KnowledgeBaseContents tables;
  std::mutex mutex;                  // guards the three below while the first scene is made
  std::optional<base::Scene> first;  // the viewpoints, built once (M2D is the same for every seed)
  std::string first_map;
  fs::path topomap;
};

ScenarioMaker::ScenarioMaker(fs::path dir, std::uint64_t first_seed) : impl_(std::make_unique<Impl>()) {
  const fs::path data = QAVIEW_EXAMPLE_DATA_DIR;
  impl_->tables = world::read_knowledge_base_csv(data / "people.csv", data / "locations.csv", data / "targets.csv");
  impl_->dir = std::move(dir);
  impl_->first_seed = first_seed;
  impl_->topomap = impl_->dir / "topomap.json";
  fs::create_directories(impl_->dir);
}

ScenarioMaker::~ScenarioMaker() = default;

Scenario ScenarioMaker::make(const std::string& qid, int i) {
  const auto& tables = impl_->tables;
  const auto& topomap = impl_->topomap;
  const auto& dir = impl_->dir;
  const auto first_seed = impl_->first_seed;
  Scenario s;
  s.index = i;
  const bool yes = i % 2 == 0;
  s.seed = first_seed + static_cast<std::uint64_t>(i);
  examples::BuildingOptions options;
  options.seed = s.seed;
  auto b = examples::generate_building(tables, options);
  std::string target_person;
  if (qid == "Q1") {
    const Staff& who = kStaff[static_cast<std::size_t>(i / 2) % std::size(kStaff)];
    target_person = who.name;
    // The generator's own worlds: the next seed where the person's presence is as wanted.
    for (int tries = 0; present(b, who.name) != yes; ++tries) {
      if (tries > 200) throw InvalidArgument("seed", "no seed gives the wanted presence of " + target_person);
      s.seed += 1000;
      options.seed = s.seed;
      b = examples::generate_building(tables, options);
    }
    std::string office;
    for (const auto& p : b.knowledge.people)
      if (p.name == who.name && p.office) office = *p.office;
    s.question = {qid, std::string("Is ") + who.name + " in " + who.pronoun + " office?", {office, "person"}};
  } else if (qid == "Q6") {
    // Two places the food may be: the counter along the south wall and the table in the middle.
    // Yes: on one of them (the table on runs 0 mod 4, the counter on 2 mod 4); no: on neither.
    s.question = {qid, "Is there food in the kitchen?", {"kitchen", "food"}};
    const double table_y = 15.0;
    for (auto& o : b.truth.objects) {
      if (o.object != "food" || o.location != "kitchen") continue;
      const bool on_table = std::abs(o.center.y() - table_y) < 0.5;
      const bool wanted = yes && on_table == (i % 4 == 0);
      if (o.present != wanted)
        s.changes.push_back(std::string(wanted ? "food put on the " : "food taken off the ") +
                            (on_table ? "table" : "counter"));
      o.present = wanted;
    }
  } else if (qid == "Q7") {
    // A person who may sit at either end of the conference table (the west end on runs 0 mod 4,
    // the east end on 2 mod 4); no: nobody in the room.
    s.question = {qid, "Is anybody in the conference room?", {"conference_room", "person"}};
    auto& people = b.truth.people_present;
    const auto n = std::erase_if(people, [](const auto& p) { return p.location == "conference_room"; });
    if (n) s.changes.push_back(std::to_string(n) + " people removed");
    if (yes) {
      const Eigen::Vector2d seat = i % 4 == 0 ? Eigen::Vector2d(1.45, 14.7) : Eigen::Vector2d(5.55, 14.7);
      people.push_back({"", "conference_room", seat, 1.3, ""});
      s.changes.push_back(std::string("a visitor seated at the ") + (i % 4 == 0 ? "west" : "east") + " end");
    }
  } else if (qid == "Q5") {
    s.question = {qid, "Is there a stapler in the printer room?", {"printer_room", "stapler"}};
    for (auto& o : b.truth.objects)
      if (o.object == "stapler" && o.location == "printer_room" && o.present != yes) {
        o.present = yes;
        s.changes.push_back(yes ? "stapler put back" : "stapler removed");
      }
  } else {
    const auto room = std::find_if(std::begin(kRooms), std::end(kRooms), [&](const Room& r) { return r.id == qid; });
    if (room == std::end(kRooms)) throw InvalidArgument("questions", "unknown question id '" + qid + "'");
    s.question = {qid, room->question, {room->location, "person"}};
    s.changes = force_room(b, *room, yes, s.seed);
  }
  const fs::path world_dir = dir / (qid + "_" + std::to_string(i));
  examples::write_building(b, world_dir);
  // The true targets' label instances, as truth.json names them.
  const auto truth = json::parse(read_file(world_dir / "truth.json"));
  std::vector<std::string> targets;
  if (qid == "Q5" || qid == "Q6") {
    for (const auto& o : truth.at("objects"))
      if (o.at("object") == s.question.judged.target && o.at("location") == s.question.judged.location &&
          o.at("present").get<bool>())
        targets.push_back(o.at("instance"));
  } else {
    for (const auto& p : truth.at("people_present"))
      if (qid == "Q1" ? p.at("name") == target_person : p.at("location") == s.question.judged.location)
        targets.push_back(p.at("instance"));
  }
  const std::string& at = s.question.judged.location;
  for (const auto& d : truth.at("doors"))
    if (d.at("location") == at && d.at("state") != d.at("prior_state"))
      s.differs.push_back(d.at("id").get<std::string>() + " " + d.at("state").get<std::string>());
  for (const auto& w : truth.at("windows"))
    if (w.at("location") == at && w.at("blinds") == "down")
      s.differs.push_back("blinds down on " + w.at("id").get<std::string>());
  for (const auto& o : truth.at("objects"))
    if (o.at("location") == at && o.at("present").get<bool>() && !o.at("in_prior").get<bool>())
      s.differs.push_back(o.at("instance").get<std::string>() + " not in the prior");
  for (const auto& p : truth.at("people_present"))
    if (p.contains("doorway") && p.at("location") == at)
      s.differs.push_back("a visitor in " + p.at("doorway").get<std::string>());
  if (yes == targets.empty())
    throw InvalidArgument("truth", "the forced truth of " + world_dir.string() + " did not hold");
  const std::string map = read_file(world_dir / "floor.pgm");
  const base::Scene* first = nullptr;
  {
    // Once made, the first scene is only read.
    std::lock_guard lock(impl_->mutex);
    if (!impl_->first) {
      base::SceneSources sources;
      sources.world = world_dir / "world.yaml";
      impl_->first.emplace(base::load_scene(sources));
      topology::save_topological_map_json(impl_->first->topomap, topomap);
      impl_->first_map = map;
    }
    first = &*impl_->first;
    if (map == impl_->first_map) s.trial.topomap = topomap;
  }
  s.trial.world = world_dir / "world.yaml";
  s.trial.query = base::Query::ask(s.question.text);
  s.trial.judged = s.question.judged;
  s.trial.truth_yes = yes;
  s.trial.seed = s.seed;
  s.trial.targets = targets;
  s.start = "reception";
  if (i % 4 >= 2) {
    s.trial.start = fitting_start(*first, world_dir / "truth.bt", random_starts(*first, b, s.seed, 32));
    if (s.trial.start) s.start = "random";
  }
  return s;
}

}  // namespace qaview::experiment::bench
