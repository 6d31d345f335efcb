//! Candidate inferences: facts of one case that a mapping carries over to the
//! other, with skolem entities standing for unmapped entities.

use candor_kb::Term;

use crate::case::{Case, ItemId, ItemKind, Terms};

/// The symbol heading a skolem term: `(:skolem deer)` stands for "the counterpart of deer".
pub const SKOLEM: &str = ":skolem";

const NONE: u32 = u32::MAX;

/// The inferences `mapping` (each `from` item's counterpart in `to`, or `u32::MAX`)
/// suggests: every top-level `from` expression outside the mapping that shares
/// some part with it, translated into `to`'s terms. Unmapped entities become
/// skolems, except numbers and strings, which stand for themselves.
pub(crate) fn candidate_inferences(
    from: &Case,
    to: &mut Terms,
    mapping: &[u32],
    entity_supported: bool,
) -> Vec<Term> {
    let roots: Vec<ItemId> = (0..from.items.len() as ItemId)
        .filter(|&id| {
            matches!(from.items[id as usize].kind, ItemKind::Expr { .. }) && from.is_root(id)
        })
        .collect();
    inferences_from(from, to, mapping, entity_supported, &roots)
}

/// Like [`candidate_inferences`], but from every stated fact of `from`, nested ones included.
pub(crate) fn fact_inferences(
    from: &Case,
    to: &mut Terms,
    mapping: &[u32],
    entity_supported: bool,
) -> Vec<Term> {
    inferences_from(from, to, mapping, entity_supported, &from.facts)
}

fn inferences_from(
    from: &Case,
    to: &mut Terms,
    mapping: &[u32],
    entity_supported: bool,
    starts: &[ItemId],
) -> Vec<Term> {
    let mut supported: Vec<Option<bool>> = vec![None; from.items.len()];
    let mut out = Vec::new();
    let skolem = Term::sym(SKOLEM);
    for &id in starts {
        if mapping[id as usize] != NONE {
            continue;
        }
        let has_support = from.items[id as usize]
            .args()
            .iter()
            .any(|&a| is_supported(from, mapping, a, entity_supported, &mut supported));
        if has_support {
            out.push(translate(from, to, mapping, id, &skolem));
        }
    }
    out
}

fn is_supported(
    case: &Case,
    mapping: &[u32],
    id: ItemId,
    entity_supported: bool,
    memo: &mut [Option<bool>],
) -> bool {
    if let Some(known) = memo[id as usize] {
        return known;
    }
    let item = &case.items[id as usize];
    let answer = match item.kind {
        ItemKind::Entity(_) => entity_supported && mapping[id as usize] != NONE,
        ItemKind::Expr { .. } => {
            mapping[id as usize] != NONE
                || item
                    .args()
                    .iter()
                    .any(|&a| is_supported(case, mapping, a, entity_supported, memo))
        }
    };
    memo[id as usize] = Some(answer);
    answer
}

fn translate(from: &Case, to: &mut Terms, mapping: &[u32], id: ItemId, skolem: &Term) -> Term {
    if mapping[id as usize] != NONE {
        return to.term(mapping[id as usize]);
    }
    match &from.items[id as usize].kind {
        // Numbers and strings denote themselves, so they carry over unchanged.
        ItemKind::Entity(literal @ (Term::Int(_) | Term::Dec(_) | Term::Str(_))) => literal.clone(),
        ItemKind::Entity(name) => Term::List(vec![skolem.clone(), name.clone()].into()),
        ItemKind::Expr { functor, args } => Term::List(
            std::iter::once(Term::Sym(*functor))
                .chain(
                    args.iter()
                        .map(|&a| translate(from, to, mapping, a, skolem)),
                )
                .collect(),
        ),
    }
}
