//! Task networks during search: persistent sequences whose items are tasks
//! or unordered groups of sequences, shared between search nodes.

use std::hash::{Hash, Hasher};
use std::sync::Arc;

use candor_kb::Term;
use rustc_hash::FxHasher;

/// A task in a network, with an identity for the decomposition tree.
#[derive(Debug)]
pub struct TaskNode {
    /// Its identity within one search.
    pub id: u32,
    /// The ground task.
    pub term: Term,
    /// SHOP `:immediate`.
    pub immediate: bool,
    /// The compound tasks it was reduced from, nearest first.
    pub ancestry: Option<Arc<Ancestor>>,
}

/// A compound task being decomposed, and the state it was reduced in.
#[derive(Debug)]
pub struct Ancestor {
    /// The ground task.
    pub term: Term,
    /// The state's hash when it was reduced.
    pub state: u64,
    /// Its own ancestors.
    pub up: Option<Arc<Ancestor>>,
}

impl Drop for Ancestor {
    // A chain is as long as the decomposition is deep: unlink it one
    // ancestor at a time rather than by recursion.
    fn drop(&mut self) {
        let mut up = self.up.take();
        while let Some(a) = up {
            up = match Arc::try_unwrap(a) {
                Ok(mut inner) => inner.up.take(),
                Err(_) => None,
            };
        }
    }
}

impl TaskNode {
    /// True when the task is being decomposed already, in the same state, by
    /// one of its ancestors: reducing it again could only repeat that.
    pub fn repeats_ancestor(&self, state: u64) -> bool {
        let mut at = &self.ancestry;
        while let Some(a) = at {
            if a.state == state && a.term == self.term {
                return true;
            }
            at = &a.up;
        }
        false
    }
}

/// An item of a sequence.
#[derive(Clone, Debug)]
pub enum Item {
    /// A task.
    Task(Arc<TaskNode>),
    /// Sequences that may be interleaved; never fewer than two.
    Unordered(Arc<[Seq]>),
}

/// An ordered sequence of items; `None` is empty.
pub type Seq = Option<Arc<Cons>>;

/// A cell of a sequence, with the hash of the sequence from here on.
#[derive(Debug)]
pub struct Cons {
    head: Item,
    tail: Seq,
    hash: u64,
}

fn item_hash(item: &Item) -> u64 {
    match item {
        Item::Task(t) => {
            let mut h = FxHasher::default();
            t.term.hash(&mut h);
            h.finish()
        }
        Item::Unordered(ms) => {
            let mut h = FxHasher::default();
            1u8.hash(&mut h);
            for m in ms.iter() {
                seq_hash(m).hash(&mut h);
            }
            h.finish()
        }
    }
}

fn seq_hash(seq: &Seq) -> u64 {
    seq.as_ref().map_or(0x51_7cc1_b727_220a, |c| c.hash)
}

/// A cell: `head` followed by `tail`.
fn cons(head: Item, tail: Seq) -> Seq {
    let mut h = FxHasher::default();
    item_hash(&head).hash(&mut h);
    seq_hash(&tail).hash(&mut h);
    let hash = h.finish();
    Some(Arc::new(Cons { head, tail, hash }))
}

/// A sequence of `items` followed by `tail`.
pub fn sequence(items: Vec<Item>, tail: Seq) -> Seq {
    items
        .into_iter()
        .rev()
        .fold(tail, |tail, head| cons(head, tail))
}

/// An unordered group as an item sequence: nothing, one sequence, or a group.
pub fn group(members: Vec<Seq>, tail: Seq) -> Seq {
    let mut members: Vec<Seq> = members.into_iter().filter(Option::is_some).collect();
    match members.len() {
        0 => tail,
        1 => concat(&members.pop().flatten(), tail),
        _ => cons(Item::Unordered(members.into()), tail),
    }
}

/// `a` followed by `b`, sharing `b`.
pub fn concat(a: &Seq, b: Seq) -> Seq {
    let mut items = Vec::new();
    let mut at = a;
    while let Some(cell) = at {
        items.push(cell.head.clone());
        at = &cell.tail;
    }
    sequence(items, b)
}

/// The tasks with nothing before them, in network order.
pub fn tops(seq: &Seq, out: &mut Vec<Arc<TaskNode>>) {
    if let Some(cell) = seq {
        match &cell.head {
            Item::Task(t) => out.push(Arc::clone(t)),
            Item::Unordered(members) => members.iter().for_each(|m| tops(m, out)),
        }
    }
}

/// The network with task `id` (one of its tops) replaced by `reduction`.
pub fn replace(seq: &Seq, id: u32, reduction: &Seq) -> Option<Seq> {
    let cell = seq.as_ref()?;
    match &cell.head {
        Item::Task(t) if t.id == id => Some(concat(reduction, cell.tail.clone())),
        Item::Task(_) => None,
        Item::Unordered(members) => {
            for (i, m) in members.iter().enumerate() {
                if let Some(new) = replace(m, id, reduction) {
                    let mut next: Vec<Seq> = members.to_vec();
                    next[i] = new;
                    return Some(group(next, cell.tail.clone()));
                }
            }
            None
        }
    }
}

/// The sequence with its first task marked immediate, in each way SHOP
/// would: one variant per member of a leading unordered group.
pub fn force_immediate(seq: &Seq) -> Vec<Seq> {
    let Some(cell) = seq else {
        return vec![None];
    };
    match &cell.head {
        Item::Task(t) if t.immediate => vec![seq.clone()],
        Item::Task(t) => vec![cons(
            Item::Task(Arc::new(TaskNode {
                id: t.id,
                term: t.term.clone(),
                immediate: true,
                ancestry: t.ancestry.clone(),
            })),
            cell.tail.clone(),
        )],
        Item::Unordered(members) => {
            if members.iter().any(starts_immediate) {
                return vec![seq.clone()];
            }
            let mut out = Vec::new();
            for (i, m) in members.iter().enumerate() {
                for variant in force_immediate(m) {
                    let mut next = members.to_vec();
                    next[i] = variant;
                    out.push(cons(Item::Unordered(next.into()), cell.tail.clone()));
                }
            }
            out
        }
    }
}

fn starts_immediate(seq: &Seq) -> bool {
    match seq {
        None => false,
        Some(cell) => match &cell.head {
            Item::Task(t) => t.immediate,
            Item::Unordered(ms) => ms.iter().any(starts_immediate),
        },
    }
}

/// A hash of the network's tasks and shape, ignoring task identities;
/// kept in each cell, so it costs nothing to ask for.
pub fn hash_network(seq: &Seq) -> u64 {
    seq_hash(seq)
}

/// The first item of a cell.
pub fn head(cell: &Cons) -> &Item {
    &cell.head
}

/// The rest of the sequence after a cell.
pub fn tail(cell: &Cons) -> &Seq {
    &cell.tail
}

/// Every task term of a network, in order, for telling reductions apart.
pub fn terms(seq: &Seq, out: &mut Vec<Term>) {
    let mut at = seq;
    while let Some(cell) = at {
        match &cell.head {
            Item::Task(t) => out.push(t.term.clone()),
            Item::Unordered(ms) => {
                out.push(Term::sym(":unordered"));
                ms.iter().for_each(|m| terms(m, out));
                out.push(Term::sym(":end"));
            }
        }
        at = &cell.tail;
    }
}
