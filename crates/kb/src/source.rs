//! The source labels Candor's components give facts, in one place, so that
//! a trace, the explanation rules' `sourceReliability` facts and the code
//! that asserts facts agree on each spelling. A label is free text: these are
//! the ones the components use, not a closed list.

/// Facts of a knowledge file before any `(source "…")`.
pub const GIVEN: &str = "Given";

/// A preference the person stated (or a case file gives as theirs).
pub const GIVEN_PREFERENCE: &str = "Given preference";

/// Something the robot saw: a placement, a cue.
pub const OBSERVED: &str = "Observed";

/// A preference the Preference Reasoner inferred from similar cases.
pub const INFERRED_BY_ANALOGY: &str = "Inferred by analogy";

/// An appointment read from the person's calendar.
pub const CALENDAR: &str = "calendar";

/// A fact derived by forward chaining.
pub const RULE_FIRED: &str = "Rule fired";

/// A goal a built-in computed, such as `(sum 1 2 3)`, in a justification.
pub const COMPUTED: &str = "Computed";

/// Commonsense from ConceptNet.
pub const CONCEPTNET: &str = "ConceptNet";

/// Commonsense from WordNet.
pub const WORDNET: &str = "WordNet";
