//! candor-dialogue: Candor's language layer. It turns what the person says
//! into a dialogue act with a term, and turns the robot's hint and
//! explanation terms into English.
//!
//! It owns the reading of utterances (tokens, contractions, misspellings,
//! numbers as words, 12- and 24-hour times), the dialogue acts and their
//! terms, the dialogue context that resolves "it", "that pill" and a bare
//! "Why?", and the realizers for hints and explanations. It does not own
//! the words or the grammar: every word, phrase, template and every rule of
//! which act an utterance makes (`understandRule`) is a fact of
//! `knowledge/pill-sorting/lexicon.krf` (with the days, slots and clock
//! hours of `vocabulary.krf`), loaded through candor-kb and indexed once by
//! [`Lexicon`]. What stays in Rust is the machinery: tokenizing, matching
//! phrases, trying the rules, filling their roles and resolving references. It does not decide what to say (the Hint
//! Engine does), what a preference implies (the Preference Reasoner) or
//! why something holds (the Explanation Synthesizer).
//!
//! # Acts and their terms
//!
//! Parts that neither the words nor the [`DialogueContext`] give are
//! variables: `?med`, `?day`, `?slot`.
//!
//! | act | example | term |
//! | --- | --- | --- |
//! | `why` | "Why?" after "Try removing a Levodopa from Wednesday." | `(onDate Levodopa Wednesday)` |
//! | `why` | "Why?" after "Try placing a Levodopa pill in the morning on Wednesday." | `(inSlot Levodopa Wednesday morning)` (the robot named a time of day) |
//! | `why` | "why Wednesday?", "why Levodopa?" | `(onDate MED DAY)`, the named parts replacing the context's |
//! | `whyNot` | "why not at noon?" | `(inSlot Levodopa Wednesday noon)`: the alternative |
//! | `whyNot` | "why not Thursday?" | `(onDate Levodopa Thursday)` |
//! | `correction` | "No, don't put that pill in the morning. I want to take it in the afternoon." | `(correction (pillAt Levodopa Wednesday morning) (pillAt Levodopa Wednesday noon))`: refused, then wanted |
//! | `statedPreference` | "Let's start by sorting the green pills." | `(prefers user (sortFirst Amlodipine))` (`(sortFirst (anyOf A B))` when several match, `(sortFirst DAY)` for a day) |
//! | `statedPreference` | "I like to take my Levodopa right before exercise." | `(prefers user (medicationBeforeActivityBy Levodopa 0))` |
//! | `statedPreference` | "I'd rather do one day at a time." | `(prefers user (sortOrder byDay))` (or `byMedication`) |
//! | `statedPreference` | "I prefer to take Vitamin D in the morning." | `(prefers user (takenAt VitaminD morning))` |
//! | `helpRequest` | "I'm stuck", "Where does the Levodopa go?" | `(requestsHelp user)`, `(requestsHelp user Levodopa)` |
//! | `acknowledge` | "Oh, right. Thank you." | `(acknowledges user TERM)`, TERM the robot's last term (or `(acknowledges user)`) |
//! | `affirm` | "yes", "that's right" | `(affirms user TERM)` |
//! | `deny` | "no, not quite" | `(denies user TERM)` |
//! | `calendar` | "I have a dance class Friday at 6pm" | `(and (isa danceClassFriday DanceClass) (onDay danceClassFriday Friday) (atTime danceClassFriday "6pm"))`; a time of day said alone is its `slotUsualTime` ("in the morning" is `"9am"`), so the calendar is only ever `isa`, `onDay` and `atTime` |
//! | `hint` | "Try placing a Levodopa pill in the morning on Wednesday." | `(addPill Levodopa 3 0)`: the robot's own hints read back; "Is anything missing on Wednesday?" gives `(addPill ?med 3 ?slot)`, "Keep going." `(encourage user)` |
//! | `unknown` | "flibber the jabberwock" | `(unknown "flibber" "jabberwock")`: the words not understood |
//! | `unknown` | "I prefer to take aspirin at bedtime" | `(unknownMedication "aspirin")`; also `unknownDay`, `unknownSlot`, `unknownActivity`: a name the lexicon does not know where one goes, never replaced by the focus |
//! | `unknown` | "I take it just before my walk" with nothing in focus | `(ambiguous statedPreference med (anyOf) (prefers user (medicationBeforeActivityBy ?med 0)))`: a question back; "Levodopa" or "the first one" said next answers it with the act and term completed |
//!
//! [`term_kinds`] lists every kind of term [`understand`] can emit with a
//! lexicon (act, rule, predicates), for a caller's contract test; [`clarify`]
//! says the `unknown…` and `ambiguous` terms ("I don't know a medication
//! called aspirin.", "Which medication do you mean: Levodopa or
//! Metformin?").
//!
//! # What "it" means
//!
//! "it", "that pill" and a bare "Why?" are about the pill the person just
//! placed or removed ([`DialogueContext::after_handling`]), else what the
//! robot last said ([`DialogueContext::after_saying`]), else the last pill
//! on the grid; see [`DialogueContext`].
//!
//! Clock times fall into slots by the lexicon's `slotStartsAt` facts (1pm is
//! noon, 6pm evening, 8pm bedtime); "eight in the evening" is 8pm, and an
//! hour said alone after "at" is pm up to `bareHourPmUpTo`.
//!
//! # Speaking
//!
//! [`say`] realizes `(addPill MED DAY SLOT)` and `(removePill MED DAY SLOT)`
//! at a hint level; the levels are whatever the lexicon has `hintTemplate`
//! facts for, and `hintPoints` says which of them point at the grid, so a
//! new level is a few facts, not code. [`explain()`] realizes an explanation's facts and its
//! conclusion (see the [`explain`](mod@explain) module for the facts it
//! speaks); [`confirm`] asks a preference or correction back ("So you prefer
//! to take Levodopa right before an activity?").
//!
//! ```
//! use candor_dialogue::{say, understand, DialogueContext, Lexicon, Act};
//! use candor_kb::read_term;
//! let lexicon = Lexicon::load_knowledge_dir(concat!(env!("CARGO_MANIFEST_DIR"),
//!     "/../../knowledge/pill-sorting")).unwrap();
//! let hint = read_term("(removePill Levodopa 3 1)", "<doc>").unwrap();
//! let directive = lexicon.hint_level("directive").unwrap();
//! let said = say(&lexicon, &hint, directive).unwrap();
//! assert_eq!(said.text, "Try removing a Levodopa from Wednesday.");
//! let context = DialogueContext::new().after_saying(&said.text, hint);
//! let why = understand(&lexicon, "Why?", &context);
//! assert_eq!(why.act, Act::Why);
//! assert_eq!(why.term.to_string(), "(onDate Levodopa Wednesday)");
//! ```

mod clarify;
mod confirm;
mod context;
mod error;
pub mod explain;
mod fill;
mod grammar;
mod lexicon;
mod reading;
mod realize;
mod roles;
mod spelling;
mod template;
mod understand;

pub use clarify::{clarify, needs_clarifying};
pub use confirm::confirm;
pub use context::{DialogueContext, Focus, Placement};
pub use error::DialogueError;
pub use explain::{explain, Explanation};
pub use lexicon::{Lexicon, Meaning, LEXICON_ROLE};
pub use reading::{ClockTime, MAX_TOKENS};
pub use realize::{say, Utterance};
pub use template::Template;
pub use understand::{term_kinds, understand, Act, TermKind, Understanding, ALL_ACTS};
