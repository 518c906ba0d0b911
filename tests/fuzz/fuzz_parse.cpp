// libFuzzer target for QuestionParser::parse: any bytes, as the question or as the asker, give a
// ParseResult (parse is noexcept);
// a valid result has descriptors whose scores are finite, in (0, 1] and sum to 1, sorted best
// first; an invalid one has a reason. A crash, hang or sanitizer report is a bug.
// The parser is built once from a small in-memory knowledge base (static state is fine in a
// fuzzer, not in the library).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "qaview/language/question_parser.hpp"
#include "qaview/world/knowledge_base.hpp"

namespace {

const qaview::language::QuestionParser& parser() {
  static const qaview::world::KnowledgeBase kb = [] {
    using qaview::world::TargetKind;
    qaview::world::KnowledgeBaseContents c;
    c.locations = {{"r10", "office", {"room 10", "office 10"}},
                   {"lab", "lab", {"the lab", "robot lab"}},
                   {"kitchen", "kitchen", {"kitchen", "coffee room"}},
                   {"mail", "mail", {"mail room", "mailroom and copy room"}}};
    c.targets = {{"person", TargetKind::Person, {"person", "anyone"}},
                 {"food", TargetKind::Object, {"food", "something to eat"}},
                 {"occupied", TargetKind::State, {"occupied", "in use", "being used"}},
                 {"door_open", TargetKind::State, {"open"}}};
    c.people = {{"José Álvarez", {"José", "Pepe"}, std::string("r10")}, {"Ann Lee", {"Ann"}, std::nullopt}};
    return qaview::world::KnowledgeBase::from_contents(c);
  }();
  static const qaview::language::QuestionParser p(kb);
  return p;
}

/// The invariants of any result.
void check(const qaview::language::ParseResult& r) {
  if (r.valid != (r.verdict == qaview::language::Verdict::Valid)) std::abort();
  if (r.valid) {
    if (r.descriptors.empty()) std::abort();
    double sum = 0.0;
    for (std::size_t i = 0; i < r.descriptors.size(); ++i) {
      const double s = r.descriptors[i].score;
      if (!std::isfinite(s) || s <= 0.0 || s > 1.0 + 1e-12) std::abort();
      if (i > 0 && r.descriptors[i - 1].score < s) std::abort();
      sum += s;
    }
    if (std::abs(sum - 1.0) > 1e-9) std::abort();
  } else if (r.reason.empty()) {
    std::abort();
  }
  (void)qaview::language::to_json(r);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  check(parser().parse(text));
  check(parser().parse(text, "José Álvarez"));             // "my …" resolved
  check(parser().parse("Is anyone in my office?", text));  // any bytes as the asker
  return 0;
}
