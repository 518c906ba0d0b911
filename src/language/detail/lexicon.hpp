#pragma once
// Closed-class English words and the part-of-speech tags the question grammar uses.
// Constant tables only (no mutable state).

#include <algorithm>
#include <iterator>
#include <string_view>
#include <utility>

namespace qaview::language::detail {

/// Word classes of the question grammar (mapped to Penn Treebank tags for output).
enum class WordClass {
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
  WordClass word_class;
  bool past = false;  // a past-tense form (was, were, did, had, came ...)
};

/// The closed-class lexicon (alphabetical order not required).
// clang-format off
inline constexpr LexEntry kLexicon[] = {
    {"the", WordClass::Det}, {"a", WordClass::Det}, {"an", WordClass::Det}, {"any", WordClass::Det},
    {"some", WordClass::Det}, {"this", WordClass::Det}, {"that", WordClass::Det}, {"these", WordClass::Det},
    {"those", WordClass::Det}, {"many", WordClass::Det}, {"much", WordClass::Det}, {"every", WordClass::Det},
    {"each", WordClass::Det}, {"no", WordClass::Det}, {"more", WordClass::Det},
    {"his", WordClass::PossPron}, {"her", WordClass::PossPron}, {"their", WordClass::PossPron},
    {"my", WordClass::PossPron}, {"your", WordClass::PossPron}, {"our", WordClass::PossPron},
    {"its", WordClass::PossPron}, {"i", WordClass::Pron}, {"you", WordClass::Pron}, {"he", WordClass::Pron},
    {"she", WordClass::Pron}, {"it", WordClass::Pron}, {"we", WordClass::Pron}, {"they", WordClass::Pron},
    {"me", WordClass::Pron}, {"him", WordClass::Pron}, {"them", WordClass::Pron}, {"us", WordClass::Pron},
    {"u", WordClass::Pron}, {"ya", WordClass::Pron}, {"anyone", WordClass::PersonPron},
    {"anybody", WordClass::PersonPron}, {"someone", WordClass::PersonPron}, {"somebody", WordClass::PersonPron},
    {"everyone", WordClass::PersonPron}, {"everybody", WordClass::PersonPron}, {"nobody", WordClass::PersonPron},
    {"people", WordClass::PersonPron}, {"person", WordClass::PersonPron}, {"persons", WordClass::PersonPron},
    {"anyone's", WordClass::PersonPron}, {"anything", WordClass::ThingPron}, {"something", WordClass::ThingPron},
    {"everything", WordClass::ThingPron}, {"nothing", WordClass::ThingPron},
    {"is", WordClass::Be}, {"are", WordClass::Be}, {"am", WordClass::Be}, {"be", WordClass::Be},
    {"isn't", WordClass::Be}, {"aren't", WordClass::Be}, {"'m", WordClass::Be}, {"'re", WordClass::Be},
    {"was", WordClass::Be, true}, {"were", WordClass::Be, true}, {"wasn't", WordClass::Be, true},
    {"weren't", WordClass::Be, true}, {"r", WordClass::Be}, {"do", WordClass::Do}, {"does", WordClass::Do},
    {"did", WordClass::Do, true}, {"don't", WordClass::Do}, {"doesn't", WordClass::Do},
    {"didn't", WordClass::Do, true}, {"has", WordClass::Have}, {"have", WordClass::Have},
    {"had", WordClass::Have, true}, {"hasn't", WordClass::Have}, {"haven't", WordClass::Have},
    {"hadn't", WordClass::Have, true}, {"can", WordClass::Modal}, {"could", WordClass::Modal},
    {"would", WordClass::Modal}, {"will", WordClass::Modal}, {"may", WordClass::Modal}, {"might", WordClass::Modal},
    {"shall", WordClass::Modal}, {"should", WordClass::Modal}, {"can't", WordClass::Modal},
    {"cant", WordClass::Modal}, {"couldn't", WordClass::Modal}, {"won't", WordClass::Modal}, {"'d", WordClass::Modal},
    {"'ll", WordClass::Modal}, {"pls", WordClass::Adverb}, {"plz", WordClass::Adverb},
    {"there", WordClass::There}, {"there's", WordClass::There},
    {"where", WordClass::Wh}, {"who", WordClass::Wh}, {"what", WordClass::Wh}, {"how", WordClass::Wh},
    {"when", WordClass::Wh}, {"why", WordClass::Wh}, {"which", WordClass::Wh}, {"whose", WordClass::Wh},
    {"whom", WordClass::Wh}, {"where's", WordClass::Wh}, {"who's", WordClass::Wh}, {"what's", WordClass::Wh},
    {"in", WordClass::LocPrep}, {"at", WordClass::LocPrep}, {"inside", WordClass::LocPrep},
    {"on", WordClass::LocPrep}, {"within", WordClass::LocPrep}, {"into", WordClass::LocPrep},
    {"near", WordClass::LocPrep}, {"by", WordClass::LocPrep}, {"outside", WordClass::LocPrep},
    {"of", WordClass::Prep}, {"for", WordClass::Prep}, {"from", WordClass::Prep}, {"with", WordClass::Prep},
    {"about", WordClass::Prep}, {"to", WordClass::Prep}, {"than", WordClass::Prep}, {"like", WordClass::Prep},
    {"over", WordClass::Prep}, {"after", WordClass::Prep}, {"before", WordClass::Prep, true},
    {"since", WordClass::Prep}, {"until", WordClass::Prep}, {"during", WordClass::Prep},
    {"if", WordClass::Comp}, {"whether", WordClass::Comp}, {"and", WordClass::Conj}, {"or", WordClass::Conj},
    {"but", WordClass::Conj}, {"nor", WordClass::Conj}, {"&", WordClass::Conj},
    {"check", WordClass::FrameVerb}, {"see", WordClass::FrameVerb}, {"look", WordClass::FrameVerb},
    {"tell", WordClass::FrameVerb}, {"know", WordClass::FrameVerb}, {"find", WordClass::FrameVerb},
    {"verify", WordClass::FrameVerb}, {"confirm", WordClass::FrameVerb}, {"determine", WordClass::FrameVerb},
    {"figure", WordClass::FrameVerb}, {"let", WordClass::FrameVerb}, {"wonder", WordClass::FrameVerb},
    {"wondering", WordClass::FrameVerb}, {"want", WordClass::FrameVerb}, {"wanted", WordClass::FrameVerb},
    {"need", WordClass::FrameVerb}, {"mind", WordClass::FrameVerb}, {"try", WordClass::FrameVerb},
    {"ask", WordClass::FrameVerb}, {"make", WordClass::FrameVerb}, {"sure", WordClass::FrameVerb},
    {"inspect", WordClass::FrameVerb}, {"show", WordClass::FrameVerb}, {"checking", WordClass::FrameVerb},
    {"looking", WordClass::FrameVerb}, {"seeing", WordClass::FrameVerb}, {"telling", WordClass::FrameVerb},
    {"finding", WordClass::FrameVerb}, {"peek", WordClass::FrameVerb}, {"glance", WordClass::FrameVerb},
    {"examine", WordClass::FrameVerb}, {"scan", WordClass::FrameVerb}, {"view", WordClass::FrameVerb},
    {"observe", WordClass::FrameVerb}, {"search", WordClass::FrameVerb}, {"go", WordClass::FrameVerb},
    {"quickly", WordClass::Adverb}, {"kindly", WordClass::Adverb}, {"please", WordClass::Adverb},
    {"out", WordClass::Particle}, {"notice", WordClass::FrameVerb}, {"say", WordClass::FrameVerb},
    {"wonderin", WordClass::FrameVerb}, {"come", WordClass::Verb}, {"came", WordClass::Verb, true},
    {"use", WordClass::Verb}, {"used", WordClass::Verb, true}, {"using", WordClass::Verb}, {"work", WordClass::Verb},
    {"working", WordClass::Verb}, {"worked", WordClass::Verb, true}, {"sit", WordClass::Verb},
    {"sitting", WordClass::Verb}, {"sat", WordClass::Verb, true}, {"stay", WordClass::Verb},
    {"staying", WordClass::Verb}, {"stayed", WordClass::Verb, true}, {"wait", WordClass::Verb},
    {"waiting", WordClass::Verb}, {"waited", WordClass::Verb, true}, {"left", WordClass::Verb, true},
    {"leave", WordClass::Verb}, {"went", WordClass::Verb, true}, {"arrive", WordClass::Verb},
    {"arrived", WordClass::Verb, true}, {"deliver", WordClass::Verb}, {"delivered", WordClass::Verb, true},
    {"dropped", WordClass::Verb, true}, {"eat", WordClass::Verb}, {"eating", WordClass::Verb},
    {"ate", WordClass::Verb, true}, {"meet", WordClass::Verb}, {"met", WordClass::Verb, true},
    {"hanging", WordClass::Verb}, {"standing", WordClass::Verb}, {"lying", WordClass::Verb},
    {"sitting", WordClass::Verb}, {"get", WordClass::Verb}, {"got", WordClass::Verb, true},
    {"bring", WordClass::Verb}, {"brought", WordClass::Verb, true}, {"take", WordClass::Verb},
    {"took", WordClass::Verb, true}, {"put", WordClass::Verb}, {"print", WordClass::Verb}, {"turn", WordClass::Verb},
    {"move", WordClass::Verb}, {"drive", WordClass::Verb}, {"fetch", WordClass::Verb}, {"call", WordClass::Verb},
    {"send", WordClass::Verb}, {"give", WordClass::Verb}, {"buy", WordClass::Verb}, {"think", WordClass::Verb},
    {"left", WordClass::Verb, true}, {"seen", WordClass::Verb, true}, {"saw", WordClass::Verb, true},
    {"here", WordClass::Particle}, {"around", WordClass::Particle}, {"present", WordClass::Particle},
    {"back", WordClass::Particle}, {"in", WordClass::LocPrep},
    {"today", WordClass::Adverb}, {"now", WordClass::Adverb}, {"currently", WordClass::Adverb},
    {"still", WordClass::Adverb}, {"also", WordClass::Adverb}, {"just", WordClass::Adverb},
    {"again", WordClass::Adverb}, {"really", WordClass::Adverb}, {"maybe", WordClass::Adverb},
    {"perhaps", WordClass::Adverb}, {"actually", WordClass::Adverb}, {"ever", WordClass::Adverb},
    {"right", WordClass::Adverb}, {"already", WordClass::Adverb}, {"yet", WordClass::Adverb},
    {"yesterday", WordClass::Adverb, true}, {"earlier", WordClass::Adverb, true}, {"ago", WordClass::Adverb, true},
    {"last", WordClass::Adverb, true}, {"previously", WordClass::Adverb, true}, {"tonight", WordClass::Adverb},
    {"anywhere", WordClass::Adverb}, {"somewhere", WordClass::Adverb}, {"everywhere", WordClass::Adverb},
    {"hi", WordClass::Intj}, {"hello", WordClass::Intj}, {"hey", WordClass::Intj}, {"ok", WordClass::Intj},
    {"okay", WordClass::Intj}, {"thanks", WordClass::Intj}, {"thank", WordClass::Intj}, {"um", WordClass::Intj},
    {"uh", WordClass::Intj}, {"so", WordClass::Intj}, {"well", WordClass::Intj}, {"excuse", WordClass::Intj},
    {"sorry", WordClass::Intj}, {"yo", WordClass::Intj}, {"hmm", WordClass::Intj}, {"oh", WordClass::Intj},
    {"dear", WordClass::Intj}, {"robot", WordClass::Intj}, {"quick", WordClass::Intj}, {"question", WordClass::Intj},
    {"not", WordClass::Neg}, {"n't", WordClass::Neg}, {"being", WordClass::Being}, {"been", WordClass::Being, true},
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

/// Parts and features of a place whose state a question may ask ("the door to the lab", "the
/// lab's window", "the lights in the kitchen").
inline constexpr std::string_view kStructureWords[] = {"door",     "doors",    "window",   "windows", "light",
                                                       "lights",   "lamp",     "lamps",    "blinds",  "blind",
                                                       "curtains", "shutters", "entrance", "doorway", "gate"};

/// Adjectives of quality or opinion. Said of a person or a place ("Is Mike nice?", "Is the
/// coffee in the kitchen good?") they ask what a camera cannot check.
inline constexpr std::string_view kQualityWords[] = {
    "nice",        "kind",      "friendly",    "unfriendly", "mean",   "rude",        "polite", "good",   "bad",
    "great",       "awesome",   "terrible",    "smart",      "clever", "intelligent", "stupid", "funny",  "boring",
    "interesting", "happy",     "sad",         "angry",      "grumpy", "tall",        "short",  "pretty", "beautiful",
    "ugly",        "handsome",  "cute",        "helpful",    "lazy",   "strict",      "fair",   "honest", "cool",
    "competent",   "reliable",  "married",     "single",     "rich",   "young",       "old",    "clean",  "dirty",
    "tidy",        "messy",     "comfortable", "cozy",       "cosy",   "pleasant",    "quiet",  "noisy",  "loud",
    "safe",        "dangerous", "tasty",       "delicious",  "fresh",  "expensive",   "cheap",  "big",    "small",
    "large",       "huge",      "tiny",        "new",        "modern", "warm",        "cold",   "hot",    "nicer",
    "better",      "worse",     "best",        "worst"};

/// Words of place said of a person or thing ("Is Mike downstairs?"): never a quality.
inline constexpr std::string_view kPlaceWords[] = {"downstairs", "upstairs", "nearby", "away",      "home",
                                                   "outside",    "inside",   "abroad", "elsewhere", "offsite",
                                                   "onsite",     "overseas", "here",   "there"};

/// Ordinal words and their numbers, to match a qualifier with a name ("the second kitchen" and
/// "kitchen 2").
inline constexpr std::pair<std::string_view, std::string_view> kOrdinals[] = {
    {"first", "1"}, {"second", "2"}, {"third", "3"}, {"fourth", "4"}, {"fifth", "5"}, {"sixth", "6"},
    {"1st", "1"},   {"2nd", "2"},    {"3rd", "3"},   {"4th", "4"},    {"5th", "5"},   {"6th", "6"},
    {"one", "1"},   {"two", "2"},    {"three", "3"}, {"four", "4"}};

/// Words that open a hypothetical ("what if", "suppose …"), at the start of a sentence.
inline constexpr std::string_view kHypotheticalStarts[] = {"suppose",  "supposing", "imagine", "hypothetically",
                                                           "assuming", "assume",    "pretend"};

/// Words asking for advice or a recommendation ("what do you recommend", "any suggestion").
inline constexpr std::string_view kAdviceWords[] = {"recommend", "recommendation", "suggest", "suggestion",
                                                    "advise",    "advice",         "ought"};

/// Whether `word` is in one of the word tables above.
template <std::size_t N>
bool in_table(const std::string_view (&table)[N], std::string_view word) {
  return std::find(std::begin(table), std::end(table), word) != std::end(table);
}

}  // namespace qaview::language::detail
