// JSON output of a ParseResult (nlohmann_json stays private to the library).
#include <nlohmann/json.hpp>

#include "qaview/language/question_parser.hpp"

namespace qaview::language {

std::string to_json(const ParseResult& r) {
  nlohmann::ordered_json j;
  j["valid"] = r.valid;
  j["verdict"] = std::string(to_string(r.verdict));
  j["reason"] = r.reason;
  j["tense"] = std::string(to_string(r.tense));
  j["retrospective"] = r.retrospective();
  j["relation"] = r.relation;
  nlohmann::ordered_json ds = nlohmann::ordered_json::array();
  for (const auto& d : r.descriptors)
    ds.push_back(
        {{"location", d.location},
         {"target", d.target},
         {"score", d.score},
         {"matched_via",
          {{"location", std::string(to_string(d.location_via))}, {"target", std::string(to_string(d.target_via))}}}});
  j["descriptors"] = ds;
  j["modifiers"] = r.modifiers;
  nlohmann::ordered_json qs = nlohmann::ordered_json::array();
  for (const auto& q : r.qualifiers) qs.push_back({{"text", q.text}, {"verified", q.verified}});
  j["qualifiers"] = qs;
  j["part"] = r.part;
  j["asker"] = r.asker;
  j["asker_error"] = r.asker_error;
  nlohmann::ordered_json ts = nlohmann::ordered_json::array();
  for (const auto& t : r.tokens) ts.push_back({{"text", t.text}, {"tag", t.tag}});
  j["tokens"] = ts;
  j["tree"] = r.tree;
  // Invalid UTF-8 cannot reach here (normalisation replaced it), but never throw on output.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace qaview::language
