#pragma once
// Closed-class English words and the part-of-speech tags the question grammar uses.
// Constant tables only (no mutable state).

#include <string_view>
#include <utility>

namespace qaview::language::detail {

/// Word classes of the question grammar (mapped to Penn Treebank tags for output).
enum class Cls {
  Unknown,     // content word: noun by default
  Det,         // the, a, any, some, many
  PossPron,    // his, her, their, my, your, our, its
  Pron,        // i, you, he, she, it, we, they, me, him, them, us
  PersonPron,  // anyone, someone, somebody, people ...
  ThingPron,   // anything, something
  Be,          // is, are, was, were, am, be, isn't ...
  Do,          // do, does, did
  Have,        // has, have, had
  Modal,       // can, could, would, will ...
  There,       // existential there (resolved in context)
  Wh,          // where, who, what, how, when, why, which
  LocPrep,     // in, at, inside, on, within, into, near, by
  Prep,        // of, for, from, with, about, to, than
  Comp,        // if, whether
  Conj,        // and, or
  FrameVerb,   // check, see, look, tell, know ... (introduce an embedded check)
  Verb,        // other verbs: come, use, work, sit ...
  Particle,    // here, around, present, back, available? (default-location particles)
  Adverb,      // please, now, currently, still, also, just ...
  Intj,        // hi, hello, hey, ok, thanks, um
  Neg,         // not, n't
  Being,       // being, been (auxiliary participles)
  Number       // digits
};

struct LexEntry {
  std::string_view word;
  Cls cls;
  bool past = false;  // a past-tense form (was, were, did, had, came ...)
};

/// The closed-class lexicon (alphabetical order not required).
// clang-format off
inline constexpr LexEntry kLexicon[] = {
    {"the", Cls::Det}, {"a", Cls::Det}, {"an", Cls::Det}, {"any", Cls::Det}, {"some", Cls::Det},
    {"this", Cls::Det}, {"that", Cls::Det}, {"these", Cls::Det}, {"those", Cls::Det}, {"many", Cls::Det},
    {"much", Cls::Det}, {"every", Cls::Det}, {"each", Cls::Det}, {"no", Cls::Det}, {"more", Cls::Det},
    {"his", Cls::PossPron}, {"her", Cls::PossPron}, {"their", Cls::PossPron}, {"my", Cls::PossPron},
    {"your", Cls::PossPron}, {"our", Cls::PossPron}, {"its", Cls::PossPron},
    {"i", Cls::Pron}, {"you", Cls::Pron}, {"he", Cls::Pron}, {"she", Cls::Pron}, {"it", Cls::Pron},
    {"we", Cls::Pron}, {"they", Cls::Pron}, {"me", Cls::Pron}, {"him", Cls::Pron}, {"them", Cls::Pron},
    {"us", Cls::Pron}, {"u", Cls::Pron}, {"ya", Cls::Pron},
    {"anyone", Cls::PersonPron}, {"anybody", Cls::PersonPron}, {"someone", Cls::PersonPron},
    {"somebody", Cls::PersonPron}, {"everyone", Cls::PersonPron}, {"everybody", Cls::PersonPron},
    {"nobody", Cls::PersonPron}, {"people", Cls::PersonPron}, {"person", Cls::PersonPron},
    {"persons", Cls::PersonPron}, {"anyone's", Cls::PersonPron},
    {"anything", Cls::ThingPron}, {"something", Cls::ThingPron}, {"everything", Cls::ThingPron},
    {"nothing", Cls::ThingPron},
    {"is", Cls::Be}, {"are", Cls::Be}, {"am", Cls::Be}, {"be", Cls::Be}, {"isn't", Cls::Be},
    {"aren't", Cls::Be}, {"'m", Cls::Be}, {"'re", Cls::Be}, {"was", Cls::Be, true}, {"were", Cls::Be, true},
    {"wasn't", Cls::Be, true}, {"weren't", Cls::Be, true}, {"r", Cls::Be},
    {"do", Cls::Do}, {"does", Cls::Do}, {"did", Cls::Do, true}, {"don't", Cls::Do}, {"doesn't", Cls::Do},
    {"didn't", Cls::Do, true},
    {"has", Cls::Have}, {"have", Cls::Have}, {"had", Cls::Have, true}, {"hasn't", Cls::Have},
    {"haven't", Cls::Have}, {"hadn't", Cls::Have, true},
    {"can", Cls::Modal}, {"could", Cls::Modal}, {"would", Cls::Modal}, {"will", Cls::Modal},
    {"may", Cls::Modal}, {"might", Cls::Modal}, {"shall", Cls::Modal}, {"should", Cls::Modal},
    {"can't", Cls::Modal}, {"cant", Cls::Modal}, {"couldn't", Cls::Modal}, {"won't", Cls::Modal},
    {"'d", Cls::Modal}, {"'ll", Cls::Modal}, {"pls", Cls::Adverb}, {"plz", Cls::Adverb},
    {"there", Cls::There}, {"there's", Cls::There},
    {"where", Cls::Wh}, {"who", Cls::Wh}, {"what", Cls::Wh}, {"how", Cls::Wh}, {"when", Cls::Wh},
    {"why", Cls::Wh}, {"which", Cls::Wh}, {"whose", Cls::Wh}, {"whom", Cls::Wh}, {"where's", Cls::Wh},
    {"who's", Cls::Wh}, {"what's", Cls::Wh},
    {"in", Cls::LocPrep}, {"at", Cls::LocPrep}, {"inside", Cls::LocPrep}, {"on", Cls::LocPrep},
    {"within", Cls::LocPrep}, {"into", Cls::LocPrep}, {"near", Cls::LocPrep}, {"by", Cls::LocPrep},
    {"outside", Cls::LocPrep},
    {"of", Cls::Prep}, {"for", Cls::Prep}, {"from", Cls::Prep}, {"with", Cls::Prep}, {"about", Cls::Prep},
    {"to", Cls::Prep}, {"than", Cls::Prep}, {"like", Cls::Prep}, {"over", Cls::Prep}, {"after", Cls::Prep},
    {"before", Cls::Prep, true}, {"since", Cls::Prep}, {"until", Cls::Prep}, {"during", Cls::Prep},
    {"if", Cls::Comp}, {"whether", Cls::Comp},
    {"and", Cls::Conj}, {"or", Cls::Conj}, {"but", Cls::Conj}, {"nor", Cls::Conj}, {"&", Cls::Conj},
    {"check", Cls::FrameVerb}, {"see", Cls::FrameVerb}, {"look", Cls::FrameVerb}, {"tell", Cls::FrameVerb},
    {"know", Cls::FrameVerb}, {"find", Cls::FrameVerb}, {"verify", Cls::FrameVerb},
    {"confirm", Cls::FrameVerb}, {"determine", Cls::FrameVerb}, {"figure", Cls::FrameVerb},
    {"let", Cls::FrameVerb}, {"wonder", Cls::FrameVerb}, {"wondering", Cls::FrameVerb},
    {"want", Cls::FrameVerb}, {"wanted", Cls::FrameVerb}, {"need", Cls::FrameVerb}, {"mind", Cls::FrameVerb},
    {"try", Cls::FrameVerb}, {"ask", Cls::FrameVerb}, {"make", Cls::FrameVerb}, {"sure", Cls::FrameVerb},
    {"inspect", Cls::FrameVerb}, {"show", Cls::FrameVerb}, {"checking", Cls::FrameVerb},
    {"looking", Cls::FrameVerb}, {"seeing", Cls::FrameVerb}, {"telling", Cls::FrameVerb},
    {"finding", Cls::FrameVerb}, {"peek", Cls::FrameVerb}, {"glance", Cls::FrameVerb},
    {"examine", Cls::FrameVerb}, {"scan", Cls::FrameVerb}, {"view", Cls::FrameVerb},
    {"observe", Cls::FrameVerb}, {"search", Cls::FrameVerb}, {"go", Cls::FrameVerb},
    {"quickly", Cls::Adverb}, {"kindly", Cls::Adverb}, {"please", Cls::Adverb}, {"out", Cls::Particle},
    {"notice", Cls::FrameVerb}, {"say", Cls::FrameVerb}, {"wonderin", Cls::FrameVerb},
    {"come", Cls::Verb}, {"came", Cls::Verb, true}, {"use", Cls::Verb}, {"used", Cls::Verb, true},
    {"using", Cls::Verb}, {"work", Cls::Verb}, {"working", Cls::Verb}, {"worked", Cls::Verb, true},
    {"sit", Cls::Verb}, {"sitting", Cls::Verb}, {"sat", Cls::Verb, true}, {"stay", Cls::Verb},
    {"staying", Cls::Verb}, {"stayed", Cls::Verb, true}, {"wait", Cls::Verb}, {"waiting", Cls::Verb},
    {"waited", Cls::Verb, true}, {"left", Cls::Verb, true}, {"leave", Cls::Verb}, {"went", Cls::Verb, true},
    {"arrive", Cls::Verb}, {"arrived", Cls::Verb, true}, {"deliver", Cls::Verb},
    {"delivered", Cls::Verb, true}, {"dropped", Cls::Verb, true}, {"eat", Cls::Verb},
    {"eating", Cls::Verb}, {"ate", Cls::Verb, true}, {"meet", Cls::Verb}, {"met", Cls::Verb, true},
    {"hanging", Cls::Verb}, {"standing", Cls::Verb}, {"lying", Cls::Verb}, {"sitting", Cls::Verb},
    {"get", Cls::Verb}, {"got", Cls::Verb, true}, {"bring", Cls::Verb}, {"brought", Cls::Verb, true},
    {"take", Cls::Verb}, {"took", Cls::Verb, true}, {"put", Cls::Verb}, {"print", Cls::Verb},
    {"turn", Cls::Verb}, {"move", Cls::Verb}, {"drive", Cls::Verb}, {"fetch", Cls::Verb},
    {"call", Cls::Verb}, {"send", Cls::Verb}, {"give", Cls::Verb}, {"buy", Cls::Verb}, {"think", Cls::Verb},
    {"left", Cls::Verb, true}, {"seen", Cls::Verb, true}, {"saw", Cls::Verb, true},
    {"here", Cls::Particle}, {"around", Cls::Particle}, {"present", Cls::Particle}, {"back", Cls::Particle},
    {"in", Cls::LocPrep}, {"today", Cls::Adverb}, {"now", Cls::Adverb}, {"currently", Cls::Adverb},
    {"still", Cls::Adverb}, {"also", Cls::Adverb}, {"just", Cls::Adverb}, {"again", Cls::Adverb},
    {"really", Cls::Adverb}, {"maybe", Cls::Adverb}, {"perhaps", Cls::Adverb}, {"actually", Cls::Adverb},
    {"ever", Cls::Adverb}, {"right", Cls::Adverb}, {"already", Cls::Adverb}, {"yet", Cls::Adverb},
    {"yesterday", Cls::Adverb, true}, {"earlier", Cls::Adverb, true}, {"ago", Cls::Adverb, true},
    {"last", Cls::Adverb, true}, {"previously", Cls::Adverb, true}, {"tonight", Cls::Adverb},
    {"anywhere", Cls::Adverb}, {"somewhere", Cls::Adverb}, {"everywhere", Cls::Adverb},
    {"hi", Cls::Intj}, {"hello", Cls::Intj}, {"hey", Cls::Intj}, {"ok", Cls::Intj}, {"okay", Cls::Intj},
    {"thanks", Cls::Intj}, {"thank", Cls::Intj}, {"um", Cls::Intj}, {"uh", Cls::Intj}, {"so", Cls::Intj},
    {"well", Cls::Intj}, {"excuse", Cls::Intj}, {"sorry", Cls::Intj}, {"yo", Cls::Intj}, {"hmm", Cls::Intj},
    {"oh", Cls::Intj}, {"dear", Cls::Intj}, {"robot", Cls::Intj}, {"quick", Cls::Intj},
    {"question", Cls::Intj},
    {"not", Cls::Neg}, {"n't", Cls::Neg},
    {"being", Cls::Being}, {"been", Cls::Being, true},
};
// clang-format on

/// Heads of time phrases: a "locative" PP over one of these is temporal ("at the moment").
inline constexpr std::string_view kTimeWords[] = {
    "moment",  "minute", "minutes", "now",       "today",    "morning",  "afternoon", "evening", "night", "week",
    "weekend", "monday", "tuesday", "wednesday", "thursday", "friday",   "saturday",  "sunday",  "hour",  "hours",
    "time",    "noon",   "o'clock", "pm",        "while",    "tomorrow", "yesterday", "day",     "second"};

/// Words that name the whole building rather than a location in it.
inline constexpr std::string_view kBuildingWords[] = {"building", "floor", "premises", "campus",    "department",
                                                      "house",    "place", "anywhere", "somewhere", "everywhere"};

/// Generic heads that mean "this person's place" when a person is mentioned ("in the office").
inline constexpr std::string_view kOfficeHeads[] = {"office",    "desk",      "cubicle", "room",
                                                    "workplace", "workspace", "place"};

/// Title words dropped from person names ("Dr. Chung").
inline constexpr std::string_view kTitles[] = {"dr",  "dr.",  "prof", "prof.", "professor", "mr",  "mr.",
                                               "mrs", "mrs.", "ms",   "ms.",   "miss",      "sir", "madam"};

/// English synonyms of state phrases, tried when a state phrase matches no name in D
/// ("being used" → "in use"). Pairs (phrase, synonym).
inline constexpr std::pair<std::string_view, std::string_view> kStateSynonyms[] = {
    {"being used", "in use"}, {"used", "in use"},     {"in use", "occupied"},  {"being used", "occupied"},
    {"busy", "occupied"},     {"taken", "occupied"},  {"occupied", "in use"},  {"occupied", "busy"},
    {"crowded", "occupied"},  {"full", "occupied"},   {"vacant", "empty"},     {"free", "empty"},
    {"available", "free"},    {"available", "empty"}, {"unoccupied", "empty"}, {"empty", "free"},
    {"deserted", "empty"},    {"unlocked", "open"},   {"opened", "open"},      {"shut", "closed"},
    {"locked", "closed"},     {"closed", "shut"},     {"lit", "lights on"},    {"illuminated", "lights on"},
    {"dark", "lights off"}};

/// Preferred corrections of a misspelt closed-class word, most common first.
inline constexpr std::string_view kCorrectable[] = {
    "the",      "there",  "is",     "are",   "was",    "were",      "anyone", "anybody", "someone",
    "somebody", "people", "his",    "her",   "their",  "in",        "at",     "inside",  "any",
    "some",     "check",  "could",  "would", "please", "whether",   "where",  "what",    "who",
    "does",     "have",   "has",    "been",  "being",  "can",       "you",    "see",     "look",
    "tell",     "know",   "office", "and",   "into",   "currently", "right",  "now",     "if"};

}  // namespace qaview::language::detail
