//! Predicate vocabularies: which predicates are relations, functions,
//! attributes or logical connectives, their arity, and which are commutative
//! or n-ary. Reads SME's `.vcb` files.

use candor_kb::{Location, Symbol};
use rustc_hash::FxHashMap;

use crate::error::AnalogyError;
use crate::lisp::{self, Datum};

/// What sort of predicate a functor is; SME matches each sort differently.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PredicateKind {
    /// A relation between things, matched only with the identical relation.
    Relation,
    /// A function denoting a thing; non-identical functions may match when their parents align.
    Function,
    /// A one-place property, matched only with the identical attribute.
    Attribute,
    /// A logical connective such as `and` or `not`.
    Logical,
}

/// What a vocabulary says about one predicate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PredicateInfo {
    /// Its sort.
    pub kind: PredicateKind,
    /// How many arguments it takes; with `n_ary`, a typical count only.
    pub arity: Option<usize>,
    /// Whether argument order does not matter.
    pub commutative: bool,
    /// Whether it takes any number of arguments.
    pub n_ary: bool,
}

impl PredicateInfo {
    /// A plain relation of any arity: what unknown predicates are taken to be.
    pub const UNKNOWN_RELATION: PredicateInfo = PredicateInfo {
        kind: PredicateKind::Relation,
        arity: None,
        commutative: false,
        n_ary: true,
    };

    /// True when `count` arguments suit this predicate.
    pub fn accepts(&self, count: usize) -> bool {
        match self.arity {
            Some(arity) if !self.n_ary => arity == count,
            _ => count >= 1,
        }
    }
}

/// A predicate vocabulary with the default used for predicates it does not know.
#[derive(Clone, Debug)]
pub struct Vocabulary {
    predicates: FxHashMap<Symbol, PredicateInfo>,
    default: PredicateInfo,
}

impl Default for Vocabulary {
    /// An empty vocabulary: every predicate is a relation, as SME assumes of undeclared ones.
    fn default() -> Self {
        Vocabulary {
            predicates: FxHashMap::default(),
            default: PredicateInfo::UNKNOWN_RELATION,
        }
    }
}

impl Vocabulary {
    /// Declares (or redeclares) a predicate.
    pub fn declare(&mut self, name: Symbol, info: PredicateInfo) {
        self.predicates.insert(name, info);
    }

    /// What the vocabulary says of `name`, or `None` when it does not know it.
    pub fn get(&self, name: Symbol) -> Option<&PredicateInfo> {
        self.predicates.get(&name)
    }

    /// What is assumed of predicates the vocabulary does not know.
    pub fn default_info(&self) -> PredicateInfo {
        self.default
    }

    /// How many predicates are declared.
    pub fn len(&self) -> usize {
        self.predicates.len()
    }

    /// True when no predicate is declared.
    pub fn is_empty(&self) -> bool {
        self.predicates.is_empty()
    }

    /// Reads a vocabulary file; see [`Vocabulary::parse_vcb`].
    pub fn read_vcb(path: &std::path::Path) -> Result<Vocabulary, AnalogyError> {
        let text = std::fs::read_to_string(path).map_err(|source| AnalogyError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Vocabulary::parse_vcb(&text, &path.display().to_string())
    }

    /// Reads SME's `.vcb` text: `(defpredicate NAME (ARG…) KIND [:n-ary? t] [:commutative? t] …)`
    /// forms; `defentity`, `defsmetype` and `in-package` forms are accepted and ignored.
    pub fn parse_vcb(text: &str, origin: &str) -> Result<Vocabulary, AnalogyError> {
        let mut vocabulary = Vocabulary::default();
        for form in lisp::read_all(text, origin)? {
            let fail = |location: &Location, message: String| AnalogyError::Syntax {
                location: location.clone(),
                message,
            };
            let Some(items) = form.list() else {
                return Err(fail(
                    &form.location,
                    format!("expected a definition, found {form}"),
                ));
            };
            let head = items.first().and_then(Datum::head_name).unwrap_or("");
            match head {
                "defpredicate" => {
                    let (name, info) = predicate_definition(items, &form.location)?;
                    vocabulary.declare(name, info);
                }
                "defentity" | "defsmetype" | "in-package" | "defdescription" => {}
                _ => {
                    return Err(fail(
                        &form.location,
                        format!("expected defpredicate or defentity, found {form}"),
                    ))
                }
            }
        }
        Ok(vocabulary)
    }
}

fn predicate_definition(
    items: &[Datum],
    location: &Location,
) -> Result<(Symbol, PredicateInfo), AnalogyError> {
    let fail = |message: String| AnalogyError::Syntax {
        location: location.clone(),
        message,
    };
    let [_, name, args, kind, options @ ..] = items else {
        return Err(fail(
            "a predicate definition is (defpredicate NAME (ARG…) KIND [:OPTION VALUE]…)".into(),
        ));
    };
    let Some(name) = name.atom() else {
        return Err(fail(format!("a predicate name is a symbol, not {name}")));
    };
    let arity = match args.list() {
        Some(list) => list.len(),
        None => {
            return Err(fail(format!(
                "{name}: the argument list must be a list, not {args}"
            )))
        }
    };
    let kind = match kind.atom() {
        Some("relation" | "taxonomy") => PredicateKind::Relation,
        Some("function") => PredicateKind::Function,
        Some("attribute") => PredicateKind::Attribute,
        Some("logical") => PredicateKind::Logical,
        _ => {
            return Err(fail(format!(
                "{name}: the kind is relation, function, attribute or logical, not {kind}"
            )))
        }
    };
    if options.len() % 2 != 0 {
        return Err(fail(format!("{name}: options come in :KEY VALUE pairs")));
    }
    let mut info = PredicateInfo {
        kind,
        arity: Some(arity),
        commutative: false,
        n_ary: false,
    };
    for pair in options.chunks(2) {
        let on = !matches!(pair[1].atom(), Some("nil" | "NIL"));
        match pair[0].atom() {
            Some(":n-ary?") => info.n_ary = on,
            Some(":commutative?") => info.commutative = on,
            _ => {}
        }
    }
    Ok((Symbol::new(name), info))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_kinds_arity_and_flags() {
        let v = Vocabulary::parse_vcb(
            "(sme:defpredicate and ((c boolean) (c boolean)) logical :n-ary? t :commutative? t)\n\
             (sme:defpredicate pressure (entity) function :expression-type number)",
            "v",
        )
        .unwrap();
        let and = v.get(Symbol::new("and")).unwrap();
        assert!(and.commutative && and.n_ary && and.kind == PredicateKind::Logical);
        let p = v.get(Symbol::new("pressure")).unwrap();
        assert_eq!((p.kind, p.arity), (PredicateKind::Function, Some(1)));
        assert!(!p.accepts(2));
    }

    #[test]
    fn bad_kind_is_an_error_with_its_line() {
        let err = Vocabulary::parse_vcb("\n(defpredicate p (a) colour)", "v.vcb").unwrap_err();
        assert!(
            err.to_string().starts_with("v.vcb:2:1: p: the kind is"),
            "{err}"
        );
    }
}
