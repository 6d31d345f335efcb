//! Cases: sets of facts held as a shared expression graph, each expression
//! typed by the vocabulary. Built from kb terms, `.krf` files or `.dgr` files.

use std::path::Path;

use candor_kb::{read_knowledge, Location, Statement, Symbol, Term};
use rustc_hash::{FxHashMap, FxHashSet};

use crate::error::{origin_only, AnalogyError};
use crate::vocabulary::{PredicateInfo, PredicateKind, Vocabulary};

/// Expressions nest at most this deep, so that matching and printing cannot exhaust the stack.
pub const MAX_HEIGHT: u32 = 400;

/// The index of an entity or expression within its case.
pub type ItemId = u32;

/// An entity or an expression of a case.
#[derive(Clone, Debug)]
pub(crate) enum ItemKind {
    /// An atom: a symbol, number or string.
    Entity(Term),
    /// A predicate applied to earlier items.
    Expr {
        /// The predicate.
        functor: Symbol,
        /// The arguments, all with smaller ids than this item.
        args: Box<[ItemId]>,
    },
}

/// An item with what the matcher needs to know about it.
#[derive(Clone, Debug)]
pub(crate) struct Item {
    /// What it is.
    pub(crate) kind: ItemKind,
    /// Its predicate's description (meaningless for entities).
    pub(crate) info: PredicateInfo,
    /// 0 for entities, otherwise one more than its highest argument.
    pub(crate) height: u32,
}

impl Item {
    /// True for expressions whose predicate is a function.
    pub(crate) fn is_function(&self) -> bool {
        matches!(self.kind, ItemKind::Expr { .. }) && self.info.kind == PredicateKind::Function
    }

    /// The expression's predicate, or `None` for an entity.
    pub(crate) fn functor(&self) -> Option<Symbol> {
        match &self.kind {
            ItemKind::Expr { functor, .. } => Some(*functor),
            ItemKind::Entity(_) => None,
        }
    }

    /// The expression's arguments (none for an entity).
    pub(crate) fn args(&self) -> &[ItemId] {
        match &self.kind {
            ItemKind::Expr { args, .. } => args,
            ItemKind::Entity(_) => &[],
        }
    }
}

#[derive(Clone, PartialEq, Eq, Hash)]
enum ItemKey {
    Entity(Term),
    Expr(Symbol, Box<[ItemId]>),
}

/// A case: a named set of facts, with identical sub-expressions shared.
#[derive(Clone, Debug)]
pub struct Case {
    name: String,
    pub(crate) items: Vec<Item>,
    pub(crate) parents: Vec<Vec<ItemId>>,
    pub(crate) facts: Vec<ItemId>,
    pub(crate) is_fact: Vec<bool>,
    pub(crate) probability: Vec<f64>,
    lookup: FxHashMap<ItemKey, ItemId>,
    warnings: Vec<String>,
    warned: FxHashSet<Symbol>,
}

impl std::fmt::Debug for ItemKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ItemKey::Entity(t) => write!(f, "{t}"),
            ItemKey::Expr(s, a) => write!(f, "{s}{a:?}"),
        }
    }
}

impl Case {
    /// An empty case called `name`.
    pub fn new(name: &str) -> Case {
        Case {
            name: name.to_owned(),
            items: Vec::new(),
            parents: Vec::new(),
            facts: Vec::new(),
            is_fact: Vec::new(),
            probability: Vec::new(),
            lookup: FxHashMap::default(),
            warnings: Vec::new(),
            warned: FxHashSet::default(),
        }
    }

    /// A case holding `facts`, typed by `vocabulary`.
    pub fn from_facts<'a>(
        name: &str,
        facts: impl IntoIterator<Item = &'a Term>,
        vocabulary: &Vocabulary,
    ) -> Result<Case, AnalogyError> {
        let mut case = Case::new(name);
        for fact in facts {
            case.add_fact(fact, vocabulary)?;
        }
        Ok(case)
    }

    /// A case holding every fact of a knowledge-base context (its ancestors' included).
    pub fn from_context(
        name: &str,
        context: &candor_kb::Context,
        vocabulary: &Vocabulary,
    ) -> Result<Case, AnalogyError> {
        Case::from_facts(name, &context.facts(), vocabulary)
    }

    /// Reads a case from a `.krf` file of facts; the case is named after the file.
    pub fn read_krf(path: &Path, vocabulary: &Vocabulary) -> Result<Case, AnalogyError> {
        let text = std::fs::read_to_string(path).map_err(|source| AnalogyError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        Case::parse_krf(&name, &text, &path.display().to_string(), vocabulary)
    }

    /// Reads a case from `.krf` text: every fact is a case fact; rules are refused.
    pub fn parse_krf(
        name: &str,
        text: &str,
        origin: &str,
        vocabulary: &Vocabulary,
    ) -> Result<Case, AnalogyError> {
        let mut case = Case::new(name);
        for item in read_knowledge(text, origin)? {
            match item.statement {
                Statement::Fact(fact) => {
                    case.add_fact_at(&fact, vocabulary, &item.location)?;
                }
                Statement::Rule(rule) => {
                    return Err(AnalogyError::BadFact {
                        location: item.location,
                        term: rule.head.to_string(),
                        why: "a case holds facts, not rules".into(),
                    })
                }
            }
        }
        Ok(case)
    }

    /// The case's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Renames the case.
    pub fn set_name(&mut self, name: &str) {
        self.name = name.to_owned();
    }

    /// Warnings raised while building the case, such as predicates the vocabulary does not know.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// How many facts the case states.
    pub fn fact_count(&self) -> usize {
        self.facts.len()
    }

    /// How many entities and expressions the case holds, nested ones included.
    pub fn item_count(&self) -> usize {
        self.items.len()
    }

    /// The case's facts, in the order they were added.
    pub fn facts(&self) -> Vec<Term> {
        self.facts.iter().map(|&f| self.term(f)).collect()
    }

    /// The case's facts with their probabilities (1 outside SAGE generalizations).
    pub fn facts_with_probability(&self) -> Vec<(Term, f64)> {
        self.facts
            .iter()
            .map(|&f| (self.term(f), self.probability[f as usize]))
            .collect()
    }

    /// The case's entities.
    pub fn entities(&self) -> Vec<Term> {
        self.items
            .iter()
            .filter_map(|item| match &item.kind {
                ItemKind::Entity(t) => Some(t.clone()),
                ItemKind::Expr { .. } => None,
            })
            .collect()
    }

    /// Adds a fact; `vocabulary` types its predicates.
    pub fn add_fact(
        &mut self,
        fact: &Term,
        vocabulary: &Vocabulary,
    ) -> Result<ItemId, AnalogyError> {
        self.add_fact_at(fact, vocabulary, &origin_only(&self.name.clone()))
    }

    /// Adds a fact with its probability (how often it held across generalized cases).
    pub fn add_fact_with_probability(
        &mut self,
        fact: &Term,
        probability: f64,
        vocabulary: &Vocabulary,
    ) -> Result<ItemId, AnalogyError> {
        let id = self.add_fact(fact, vocabulary)?;
        self.probability[id as usize] = probability.clamp(0.0, 1.0);
        Ok(id)
    }

    pub(crate) fn add_fact_at(
        &mut self,
        fact: &Term,
        vocabulary: &Vocabulary,
        location: &Location,
    ) -> Result<ItemId, AnalogyError> {
        if fact.items().is_none() {
            return Err(AnalogyError::BadFact {
                location: location.clone(),
                term: fact.to_string(),
                why: "a fact is an expression such as (flow beaker vial water pipe)".into(),
            });
        }
        let id = self.add_term(fact, vocabulary, location)?;
        self.mark_fact(id);
        Ok(id)
    }

    /// Makes `id` one of the case's stated facts.
    pub(crate) fn mark_fact(&mut self, id: ItemId) {
        if !self.is_fact[id as usize] {
            self.is_fact[id as usize] = true;
            self.facts.push(id);
        }
    }

    fn add_term(
        &mut self,
        term: &Term,
        vocabulary: &Vocabulary,
        location: &Location,
    ) -> Result<ItemId, AnalogyError> {
        let bad = |why: &str| AnalogyError::BadFact {
            location: location.clone(),
            term: term.to_string(),
            why: why.to_owned(),
        };
        match term {
            Term::Var(_) => Err(bad("case facts must be ground")),
            Term::List(items) => {
                let Some(functor) = term.functor() else {
                    return Err(bad("an expression starts with a predicate name"));
                };
                let mut args = Vec::with_capacity(items.len() - 1);
                for arg in &items[1..] {
                    args.push(self.add_term(arg, vocabulary, location)?);
                }
                self.add_expr(functor, args, vocabulary, location)
            }
            atom => Ok(self.add_entity(atom.clone())),
        }
    }

    /// Adds (or finds) the entity `atom`.
    pub(crate) fn add_entity(&mut self, atom: Term) -> ItemId {
        let key = ItemKey::Entity(atom.clone());
        if let Some(&id) = self.lookup.get(&key) {
            return id;
        }
        self.push(
            key,
            Item {
                kind: ItemKind::Entity(atom),
                info: PredicateInfo::UNKNOWN_RELATION,
                height: 0,
            },
        )
    }

    /// Adds (or finds) the expression `(functor args…)`, checking its arity against the vocabulary.
    pub(crate) fn add_expr(
        &mut self,
        functor: Symbol,
        args: Vec<ItemId>,
        vocabulary: &Vocabulary,
        location: &Location,
    ) -> Result<ItemId, AnalogyError> {
        let info = match vocabulary.get(functor) {
            Some(info) => *info,
            None => {
                if !vocabulary.is_empty() && self.warned.insert(functor) {
                    self.warnings.push(format!(
                        "{location}: the vocabulary does not know {functor}; taking it as a relation"
                    ));
                }
                vocabulary.default_info()
            }
        };
        if !info.accepts(args.len()) {
            let expression =
                expression_term(functor, args.iter().map(|&a| self.term(a))).to_string();
            return Err(AnalogyError::Arity {
                location: location.clone(),
                predicate: functor.to_string(),
                expected: info.arity.unwrap_or(1),
                found: args.len(),
                expression,
            });
        }
        let key = ItemKey::Expr(functor, args.clone().into_boxed_slice());
        if let Some(&id) = self.lookup.get(&key) {
            return Ok(id);
        }
        let height = 1 + args
            .iter()
            .map(|&a| self.items[a as usize].height)
            .max()
            .unwrap_or(0);
        if height > MAX_HEIGHT {
            return Err(AnalogyError::BadFact {
                location: location.clone(),
                term: format!("({functor} …)"),
                why: format!("expressions nest more than {MAX_HEIGHT} deep"),
            });
        }
        let id = self.push(
            key,
            Item {
                kind: ItemKind::Expr {
                    functor,
                    args: args.clone().into_boxed_slice(),
                },
                info,
                height,
            },
        );
        // An item that is an argument twice has its parent twice, as in SME.
        for a in args {
            self.parents[a as usize].push(id);
        }
        Ok(id)
    }

    fn push(&mut self, key: ItemKey, item: Item) -> ItemId {
        let id = self.items.len() as ItemId;
        self.items.push(item);
        self.parents.push(Vec::new());
        self.is_fact.push(false);
        self.probability.push(1.0);
        self.lookup.insert(key, id);
        id
    }

    /// The item for `term`, if the case holds it.
    pub(crate) fn find(&self, term: &Term) -> Option<ItemId> {
        match term {
            Term::List(items) => {
                let functor = term.functor()?;
                let args = items[1..]
                    .iter()
                    .map(|a| self.find(a))
                    .collect::<Option<Vec<_>>>()?;
                self.lookup
                    .get(&ItemKey::Expr(functor, args.into_boxed_slice()))
                    .copied()
            }
            atom => self.lookup.get(&ItemKey::Entity(atom.clone())).copied(),
        }
    }

    /// The term an item stands for.
    pub(crate) fn term(&self, id: ItemId) -> Term {
        match &self.items[id as usize].kind {
            ItemKind::Entity(t) => t.clone(),
            ItemKind::Expr { functor, args } => {
                expression_term(*functor, args.iter().map(|&a| self.term(a)))
            }
        }
    }

    /// True when the item is an argument of no other expression.
    pub(crate) fn is_root(&self, id: ItemId) -> bool {
        self.parents[id as usize].is_empty()
    }
}

/// The term `(functor args…)`.
fn expression_term(functor: Symbol, args: impl Iterator<Item = Term>) -> Term {
    Term::List(std::iter::once(Term::Sym(functor)).chain(args).collect())
}

/// A case's item terms, each made once and then shared: describing the
/// mappings of one match names the same items over and over.
pub(crate) struct Terms<'a> {
    pub(crate) case: &'a Case,
    made: Vec<Option<Term>>,
}

impl<'a> Terms<'a> {
    pub(crate) fn new(case: &'a Case) -> Terms<'a> {
        Terms {
            case,
            made: vec![None; case.items.len()],
        }
    }

    /// The term of an item, as [`Case::term`] makes it.
    pub(crate) fn term(&mut self, id: ItemId) -> Term {
        if let Some(t) = &self.made[id as usize] {
            return t.clone();
        }
        let case = self.case;
        let t = match &case.items[id as usize].kind {
            ItemKind::Entity(t) => t.clone(),
            ItemKind::Expr { functor, args } => {
                expression_term(*functor, args.iter().map(|&a| self.term(a)))
            }
        };
        self.made[id as usize] = Some(t.clone());
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use candor_kb::read_term;

    #[test]
    fn shares_identical_subexpressions() {
        let v = Vocabulary::default();
        let facts = [
            read_term("(greater (pressure beaker) (pressure vial))", "t").unwrap(),
            read_term(
                "(cause (greater (pressure beaker) (pressure vial)) (flow beaker))",
                "t",
            )
            .unwrap(),
        ];
        let case = Case::from_facts("c", &facts, &v).unwrap();
        assert_eq!(case.fact_count(), 2);
        // beaker, pressure beaker, vial, pressure vial, greater, flow, cause
        assert_eq!(case.item_count(), 7);
        assert_eq!(case.facts()[1].to_string(), facts[1].to_string());
    }

    #[test]
    fn refuses_variables_and_atoms_as_facts() {
        let v = Vocabulary::default();
        let mut case = Case::new("c");
        let err = case
            .add_fact(&read_term("(likes ?x tea)", "t").unwrap(), &v)
            .unwrap_err();
        assert!(err.to_string().contains("ground"), "{err}");
        assert!(case.add_fact(&Term::sym("tea"), &v).is_err());
    }

    #[test]
    fn unknown_predicates_warn_when_a_vocabulary_is_given() {
        let v = Vocabulary::parse_vcb("(defpredicate likes (a b) relation)", "v").unwrap();
        let mut case = Case::new("c");
        case.add_fact(&read_term("(adores ann tea)", "t").unwrap(), &v)
            .unwrap();
        assert_eq!(case.warnings().len(), 1);
        assert!(case.warnings()[0].contains("adores"));
        let err = case
            .add_fact(&read_term("(likes ann)", "t").unwrap(), &v)
            .unwrap_err();
        assert!(
            err.to_string().contains("likes takes 2 argument(s)"),
            "{err}"
        );
    }
}
