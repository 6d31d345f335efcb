//! Candidate inferences: facts of one case that a mapping carries over to the
//! other, with skolem entities standing for unmapped entities.

use candor_kb::Term;

use crate::case::{Case, ItemId, ItemKind, Terms};

/// The symbol heading a skolem term: `(:skolem deer)` stands for "the counterpart of deer".
pub const SKOLEM: &str = ":skolem";

const NONE: u32 = u32::MAX;

/// Carries `from` items into `to`'s terms under one mapping, remembering
/// what it has worked out: the candidate and the fact inferences of a mapping
/// ask about the same items.
pub(crate) struct Carrier<'m, 't, 'c, 'f> {
    from: &'f Case,
    to: &'t mut Terms<'c>,
    /// Each `from` item's counterpart in `to`, or `u32::MAX`.
    mapping: &'m [u32],
    entity_supported: bool,
    supported: Vec<Option<bool>>,
    carried: Vec<Option<Term>>,
    skolem: Term,
}

impl<'m, 't, 'c, 'f> Carrier<'m, 't, 'c, 'f> {
    pub(crate) fn new(
        from: &'f Case,
        to: &'t mut Terms<'c>,
        mapping: &'m [u32],
        entity_supported: bool,
    ) -> Carrier<'m, 't, 'c, 'f> {
        Carrier {
            from,
            to,
            mapping,
            entity_supported,
            supported: vec![None; from.items.len()],
            carried: vec![None; from.items.len()],
            skolem: Term::sym(SKOLEM),
        }
    }

    /// The inferences the mapping suggests: every top-level `from`
    /// expression outside the mapping that shares some part with it,
    /// translated into `to`'s terms. Unmapped entities become skolems, except
    /// numbers and strings, which stand for themselves.
    pub(crate) fn candidate_inferences(&mut self) -> Vec<Term> {
        let from = self.from;
        let roots: Vec<ItemId> = (0..from.items.len() as ItemId)
            .filter(|&id| {
                matches!(from.items[id as usize].kind, ItemKind::Expr { .. }) && from.is_root(id)
            })
            .collect();
        self.inferences_from(&roots)
    }

    /// Like [`Carrier::candidate_inferences`], but from every stated fact of
    /// `from`, nested ones included.
    pub(crate) fn fact_inferences(&mut self) -> Vec<Term> {
        let from = self.from;
        self.inferences_from(&from.facts)
    }

    fn inferences_from(&mut self, starts: &[ItemId]) -> Vec<Term> {
        let from = self.from;
        let mut out = Vec::new();
        for &id in starts {
            if self.mapping[id as usize] != NONE {
                continue;
            }
            let has_support = from.items[id as usize]
                .args()
                .iter()
                .any(|&a| self.is_supported(a));
            if has_support {
                out.push(self.carry(id));
            }
        }
        out
    }

    fn is_supported(&mut self, id: ItemId) -> bool {
        if let Some(known) = self.supported[id as usize] {
            return known;
        }
        let item = &self.from.items[id as usize];
        let answer = match item.kind {
            ItemKind::Entity(_) => self.entity_supported && self.mapping[id as usize] != NONE,
            ItemKind::Expr { .. } => {
                self.mapping[id as usize] != NONE
                    || item.args().iter().any(|&a| self.is_supported(a))
            }
        };
        self.supported[id as usize] = Some(answer);
        answer
    }

    fn carry(&mut self, id: ItemId) -> Term {
        if self.mapping[id as usize] != NONE {
            return self.to.term(self.mapping[id as usize]);
        }
        if let Some(t) = &self.carried[id as usize] {
            return t.clone();
        }
        let t = match &self.from.items[id as usize].kind {
            // Numbers and strings denote themselves, so they carry over unchanged.
            ItemKind::Entity(literal @ (Term::Int(_) | Term::Dec(_) | Term::Str(_))) => {
                literal.clone()
            }
            ItemKind::Entity(name) => Term::List(vec![self.skolem.clone(), name.clone()].into()),
            ItemKind::Expr { functor, args } => Term::List(
                std::iter::once(Term::Sym(*functor))
                    .chain(args.iter().map(|&a| self.carry(a)))
                    .collect(),
            ),
        };
        self.carried[id as usize] = Some(t.clone());
        t
    }
}
