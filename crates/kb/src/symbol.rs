//! Interned symbols: a name is stored once and compared as an integer.

use std::fmt;
use std::sync::{OnceLock, RwLock};

use rustc_hash::FxHashMap;

/// An interned name: a constant, a predicate, a variable name or a string's text.
///
/// Symbols compare and hash as integers. The table behind them lives for the
/// whole process, like a compiler's interner, so a `Symbol` is `Copy` and can be
/// printed without carrying the table around.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol(u32);

struct Interner {
    ids: FxHashMap<&'static str, u32>,
    names: Vec<&'static str>,
}

fn interner() -> &'static RwLock<Interner> {
    static TABLE: OnceLock<RwLock<Interner>> = OnceLock::new();
    TABLE.get_or_init(|| {
        RwLock::new(Interner {
            ids: FxHashMap::default(),
            names: Vec::new(),
        })
    })
}

impl Symbol {
    /// Interns `name` and returns its symbol.
    pub fn new(name: &str) -> Symbol {
        // A poisoned lock only means another thread panicked mid-insert of a
        // complete entry; the table itself is still consistent.
        if let Some(&id) = interner()
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .ids
            .get(name)
        {
            return Symbol(id);
        }
        let mut table = interner().write().unwrap_or_else(|e| e.into_inner());
        if let Some(&id) = table.ids.get(name) {
            return Symbol(id);
        }
        let id = u32::try_from(table.names.len()).expect("more than 4 billion symbols");
        let stored: &'static str = Box::leak(name.to_owned().into_boxed_str());
        table.names.push(stored);
        table.ids.insert(stored, id);
        Symbol(id)
    }

    /// The symbol's text.
    pub fn as_str(self) -> &'static str {
        interner().read().unwrap_or_else(|e| e.into_inner()).names[self.0 as usize]
    }
}

/// Defines functions returning symbols the engine itself uses, interned once.
macro_rules! known_symbols {
    ($($name:ident => $text:literal),* $(,)?) => {
        $(
            #[doc = concat!("The symbol `", $text, "`.")]
            pub(crate) fn $name() -> Symbol {
                static SYMBOL: OnceLock<Symbol> = OnceLock::new();
                *SYMBOL.get_or_init(|| Symbol::new($text))
            }
        )*
    };
}

known_symbols! {
    isa => "isa",
    genls => "genls",
}

impl From<&str> for Symbol {
    fn from(name: &str) -> Symbol {
        Symbol::new(name)
    }
}

impl fmt::Debug for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.as_str())
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_name_same_symbol() {
        assert_eq!(Symbol::new("Levodopa"), Symbol::new("Levodopa"));
        assert_ne!(Symbol::new("Levodopa"), Symbol::new("levodopa"));
        assert_eq!(Symbol::new("VitaminD").as_str(), "VitaminD");
    }
}
