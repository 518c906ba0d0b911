#pragma once
// A small made-up knowledge base for the language tests (independent of the example building).

#include "qaview/world/knowledge_base.hpp"

namespace qaview::test {

inline world::KnowledgeBaseContents small_kb_contents() {
  world::KnowledgeBaseContents kb;
  kb.locations = {
      {"r10", "office", {"room 10", "office 10"}}, {"r11", "office", {"room 11", "office 11"}},
      {"lab", "lab", {"the lab", "workshop"}},     {"kitchen", "kitchen", {"kitchen", "pantry"}},
      {"mail", "mail", {"mail room", "mailroom"}}, {"meeting", "conference", {"meeting room", "boardroom"}},
  };
  kb.targets = {
      {"person", world::TargetKind::Person, {"person", "someone", "anyone"}},
      {"food", world::TargetKind::Object, {"food", "snacks"}},
      {"mail", world::TargetKind::Object, {"mail", "letters"}},
      {"stapler", world::TargetKind::Object, {"stapler"}},
      {"occupied", world::TargetKind::State, {"occupied", "busy", "in use"}},
      {"empty", world::TargetKind::State, {"empty", "free"}},
      {"door_open", world::TargetKind::State, {"open"}},
  };
  kb.people = {
      {"Ada Quist", {"Ada"}, std::string("r10")},
      {"Bruno Vale", {"Bruno", "Bru"}, std::string("r11")},
      {"Cleo Marsh", {"Cleo"}, std::nullopt},
  };
  return kb;
}

inline world::KnowledgeBase small_kb() {
  return world::KnowledgeBase::from_contents(small_kb_contents());
}

}  // namespace qaview::test
