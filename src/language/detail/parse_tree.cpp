// Penn tags and bracket trees (see parse_tree.hpp).
#include "language/detail/parse_tree.hpp"

namespace qaview::language::detail {

namespace {

std::string leaf(const Token& t) {
  return "(" + t.tag + " " + t.text + ")";
}

}  // namespace

std::string penn_tag(const Token& t, WordClass c, bool past, bool person, bool state) {
  if (t.kind == TokenKind::Punctuation)
    return t.text == "," ? "," : (t.text == "?" || t.text == "." || t.text == "!") ? "." : ":";
  if (t.kind == TokenKind::Symbol) return "SYM";
  if (t.key == "'s" && c == WordClass::Unknown) return "POS";
  switch (c) {
    case WordClass::Det:
      return "DT";
    case WordClass::PossPron:
      return "PRP$";
    case WordClass::Pron:
      return "PRP";
    case WordClass::PersonPron:
    case WordClass::ThingPron:
      return "NN";
    case WordClass::Be:
    case WordClass::Do:
    case WordClass::Have:
      return past ? "VBD" : "VBZ";
    case WordClass::Modal:
      return "MD";
    case WordClass::There:
      return "EX";
    case WordClass::Wh:
      return (t.key == "who" || t.key == "what" || t.key == "whom") ? "WP" : "WRB";
    case WordClass::LocPrep:
    case WordClass::Prep:
    case WordClass::Comp:
      return t.key == "to" ? "TO" : "IN";
    case WordClass::Conj:
      return "CC";
    case WordClass::FrameVerb:
    case WordClass::Verb:
      return t.key.ends_with("ing") ? "VBG" : past ? "VBD" : "VB";
    case WordClass::Particle:
      return "RP";
    case WordClass::Adverb:
    case WordClass::Neg:
      return "RB";
    case WordClass::Intj:
      return "UH";
    case WordClass::Being:
      return past ? "VBN" : "VBG";
    case WordClass::Number:
      return "CD";
    case WordClass::Unknown:
      break;
  }
  if (state) return "JJ";
  return person ? "NNP" : "NN";
}

std::string render_chunk(const Chunk& c, const std::vector<Token>& tokens) {
  std::string inner;
  for (std::size_t k = c.begin; k < c.end; ++k) {
    if (tokens[k].kind == TokenKind::Symbol) continue;
    if (!inner.empty()) inner += ' ';
    inner += leaf(tokens[k]);
  }
  switch (c.type) {
    case ChunkType::NP:
      return "(NP " + inner + ")";
    case ChunkType::State:
      return "(ADJP " + inner + ")";
    case ChunkType::LocPP: {
      // (PP (IN in) (NP …)) with coordinated parts kept flat inside.
      std::string s = "(PP " + leaf(tokens[c.begin]) + " (NP";
      for (std::size_t k = c.begin + 1; k < c.end; ++k)
        if (tokens[k].kind != TokenKind::Symbol) s.append(" ").append(leaf(tokens[k]));
      return s + "))";
    }
    case ChunkType::Adverb:
      return c.end - c.begin > 1 ? "(ADVP " + inner + ")" : inner;
    default:
      return inner;
  }
}

void tag_for_output(std::vector<Token>& tokens, const Tags& tags, const std::vector<Chunk>& chunks,
                    const ParserTables& tables) {
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    Token& t = tokens[i];
    const bool person = tables.person_tokens.contains(t.key);
    const bool state = tables.state_words.contains(t.key);
    t.tag = penn_tag(t, tags.word_class[i], tags.past[i], person, state);
  }
  for (const Chunk& c : chunks)
    if (c.type == ChunkType::State)
      for (std::size_t k = c.begin; k < c.end; ++k)
        if (tags.word_class[k] != WordClass::Det) tokens[k].tag = "JJ";
}

std::string sentence_tree(const std::vector<const Chunk*>& sentence, const Chunk* clause_first,
                          const std::string& clause_label, const std::vector<Token>& tokens) {
  std::string frame, clause;
  bool in_clause = false;
  for (const Chunk* c : sentence) {
    if (c == clause_first) in_clause = true;
    std::string& dst = in_clause ? clause : frame;
    if (!dst.empty()) dst += ' ';
    dst += render_chunk(*c, tokens);
  }
  return "(ROOT " + (frame.empty() ? "" : "(VP " + frame + " ") + "(" + clause_label + " " + clause + ")" +
         (frame.empty() ? "" : ")") + ")";
}

std::string fragment_tree(const std::vector<Chunk>& chunks, const std::vector<Token>& tokens) {
  std::string all;
  for (const Chunk& c : chunks) all.append(all.empty() ? "" : " ").append(render_chunk(c, tokens));
  return "(ROOT (FRAG " + all + "))";
}

}  // namespace qaview::language::detail
