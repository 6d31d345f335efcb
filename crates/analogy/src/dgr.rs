//! The reader of SME description groups (`.dgr`): `defentity` forms and one
//! `defdescription` whose expressions may name each other with `:name`.

use std::path::Path;

use candor_kb::{Location, Symbol, Term};
use rustc_hash::FxHashMap;

use crate::case::{Case, ItemId};
use crate::error::AnalogyError;
use crate::lisp::{self, Datum, Value};
use crate::vocabulary::Vocabulary;

/// Reads the description in a `.dgr` file as a case.
pub fn read_dgr(path: &Path, vocabulary: &Vocabulary) -> Result<Case, AnalogyError> {
    let text = std::fs::read_to_string(path).map_err(|source| AnalogyError::Io {
        path: path.display().to_string(),
        source,
    })?;
    parse_dgr(&text, &path.display().to_string(), vocabulary)
}

/// Reads the description in `.dgr` text as a case named after the description.
pub fn parse_dgr(text: &str, origin: &str, vocabulary: &Vocabulary) -> Result<Case, AnalogyError> {
    let mut description = None;
    for form in lisp::read_all(text, origin)? {
        let Some(items) = form.list() else {
            return Err(syntax(
                &form.location,
                format!("expected a definition, found {form}"),
            ));
        };
        match items.first().and_then(Datum::head_name) {
            Some("defdescription") => {
                if description.is_some() {
                    return Err(syntax(
                        &form.location,
                        "a description group file holds one defdescription".into(),
                    ));
                }
                description = Some(form.clone());
            }
            Some("defentity" | "in-package" | "defpredicate") => {}
            _ => {
                return Err(syntax(
                    &form.location,
                    format!("expected defentity or defdescription, found {form}"),
                ))
            }
        }
    }
    let Some(description) = description else {
        return Err(syntax(
            &Location {
                origin: origin.to_owned(),
                line: 1,
                column: 1,
            },
            "no defdescription in this file".into(),
        ));
    };
    read_description(&description, vocabulary)
}

fn syntax(location: &Location, message: String) -> AnalogyError {
    AnalogyError::Syntax {
        location: location.clone(),
        message,
    }
}

fn read_description(form: &Datum, vocabulary: &Vocabulary) -> Result<Case, AnalogyError> {
    let items = form.list().unwrap_or(&[]);
    let Some(name) = items.get(1) else {
        return Err(syntax(
            &form.location,
            "a defdescription needs a name".into(),
        ));
    };
    let name = match &name.value {
        Value::Atom(text) | Value::Str(text) => text.clone(),
        Value::List(_) => {
            return Err(syntax(
                &name.location,
                "a description's name is a symbol".into(),
            ))
        }
    };
    let options = &items[2..];
    let mut expressions: Option<&[Datum]> = None;
    let mut entities: &[Datum] = &[];
    // The oldest form lists the expressions themselves right after the name.
    let (options, bare) = match options.first() {
        Some(first) if first.list().is_some() => (&options[..0], Some(options)),
        _ => (options, None),
    };
    expressions = expressions.or(bare);
    let mut at = 0;
    while at < options.len() {
        let key = options[at].atom().unwrap_or("");
        let Some(value) = options.get(at + 1) else {
            return Err(syntax(&options[at].location, format!("{key} has no value")));
        };
        match key.trim_start_matches(':') {
            "expressions" => expressions = value.list(),
            "entities" => entities = value.list().unwrap_or(&[]),
            _ => {}
        }
        at += 2;
    }
    let Some(expressions) = expressions else {
        return Err(syntax(
            &form.location,
            format!("description {name} has no expressions list"),
        ));
    };
    let mut named: FxHashMap<&str, &Datum> = FxHashMap::default();
    let mut listed = Vec::with_capacity(expressions.len());
    for entry in expressions {
        let Some(parts) = entry.list() else {
            return Err(syntax(
                &entry.location,
                format!("expected an expression, found {entry}"),
            ));
        };
        let expression = match parts.first() {
            Some(first) if first.list().is_some() => {
                let mut at = 1;
                while at < parts.len() {
                    if parts[at].atom() == Some(":name") {
                        match parts.get(at + 1).and_then(Datum::atom) {
                            Some(n) => {
                                named.insert(n, first);
                            }
                            None => {
                                return Err(syntax(
                                    &parts[at].location,
                                    ":name needs a symbol".into(),
                                ))
                            }
                        }
                    }
                    at += 2;
                }
                first
            }
            _ => entry,
        };
        listed.push(expression);
    }
    let mut builder = Builder {
        case: Case::new(&name),
        vocabulary,
        named,
        resolved: FxHashMap::default(),
        resolving: Vec::new(),
    };
    for entity in entities {
        if let Some(text) = entity.atom() {
            builder.case.add_entity(atom_term(text));
        }
    }
    for expression in listed {
        let id = builder.expression(expression)?;
        builder.case.mark_fact(id);
    }
    Ok(builder.case)
}

struct Builder<'a> {
    case: Case,
    vocabulary: &'a Vocabulary,
    named: FxHashMap<&'a str, &'a Datum>,
    resolved: FxHashMap<*const Datum, ItemId>,
    resolving: Vec<(&'a str, &'a Datum)>,
}

impl<'a> Builder<'a> {
    fn expression(&mut self, datum: &'a Datum) -> Result<ItemId, AnalogyError> {
        if let Some(&id) = self.resolved.get(&(datum as *const Datum)) {
            return Ok(id);
        }
        let parts = datum.list().unwrap_or(&[]);
        let Some(functor) = parts.first().and_then(Datum::atom) else {
            return Err(syntax(
                &datum.location,
                format!("an expression starts with a predicate, not {datum}"),
            ));
        };
        let mut args = Vec::with_capacity(parts.len().saturating_sub(1));
        for arg in &parts[1..] {
            args.push(self.argument(arg)?);
        }
        let id =
            self.case
                .add_expr(Symbol::new(functor), args, self.vocabulary, &datum.location)?;
        self.resolved.insert(datum as *const Datum, id);
        Ok(id)
    }

    fn argument(&mut self, datum: &'a Datum) -> Result<ItemId, AnalogyError> {
        match &datum.value {
            Value::List(_) => self.expression(datum),
            Value::Str(text) => Ok(self.case.add_entity(Term::string(text))),
            Value::Atom(text) => match self.named.get(text.as_str()).copied() {
                None => Ok(self.case.add_entity(atom_term(text))),
                Some(target) => {
                    if let Some(at) = self.resolving.iter().position(|(n, _)| *n == text.as_str()) {
                        let mut cycle: Vec<&str> =
                            self.resolving[at..].iter().map(|(n, _)| *n).collect();
                        cycle.push(text);
                        return Err(AnalogyError::CyclicNames {
                            location: self.resolving[at].1.location.clone(),
                            cycle: cycle.join(" -> "),
                        });
                    }
                    if self.resolving.len() >= crate::case::MAX_HEIGHT as usize {
                        return Err(syntax(
                            &datum.location,
                            "expression names nest too deeply".into(),
                        ));
                    }
                    self.resolving.push((text.as_str(), target));
                    let id = self.expression(target);
                    self.resolving.pop();
                    id
                }
            },
        }
    }
}

/// The term for an atom of a Lisp file: a number when it reads as one, else a symbol.
fn atom_term(text: &str) -> Term {
    if let Ok(i) = text.parse::<i64>() {
        return Term::Int(i);
    }
    if text.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '.') {
        if let Some(d) = text.parse::<f64>().ok().and_then(candor_kb::Decimal::new) {
            return Term::Dec(d);
        }
    }
    Term::sym(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    const VOCAB: &str =
        "(defpredicate greater (a b) relation)\n(defpredicate pressure (a) function)";

    #[test]
    fn names_refer_to_expressions() {
        let v = Vocabulary::parse_vcb(VOCAB, "v").unwrap();
        let case = parse_dgr(
            "(sme:defdescription d entities (b v)\n expressions (((pressure b) :name pb)\n ((pressure v) :name pv)\n ((greater pb pv) :name g)))",
            "d.dgr",
            &v,
        )
        .unwrap();
        let facts: Vec<String> = case.facts().iter().map(|f| f.to_string()).collect();
        assert_eq!(
            facts,
            [
                "(pressure b)",
                "(pressure v)",
                "(greater (pressure b) (pressure v))"
            ]
        );
    }

    #[test]
    fn reads_the_bare_form_with_expressions_after_the_name() {
        let v = Vocabulary::parse_vcb(VOCAB, "v").unwrap();
        let case = parse_dgr(
            "(sme::defdescription old\n (greater (pressure b) (pressure v))\n (pressure b))",
            "d",
            &v,
        )
        .unwrap();
        assert_eq!(case.fact_count(), 2);
    }

    #[test]
    fn cyclic_names_are_an_error_with_the_line() {
        let v = Vocabulary::parse_vcb(VOCAB, "v").unwrap();
        let err = parse_dgr(
            "(defdescription d expressions (\n((greater b a) :name a)\n((pressure a) :name b)))",
            "d.dgr",
            &v,
        )
        .unwrap_err();
        assert!(matches!(err, AnalogyError::CyclicNames { .. }), "{err}");
        assert!(err.to_string().starts_with("d.dgr:"), "{err}");
        assert!(
            err.to_string().contains("a -> b -> a") || err.to_string().contains("b -> a -> b"),
            "{err}"
        );
    }

    #[test]
    fn garbage_is_an_error_never_a_panic() {
        let tokens = [
            "(",
            ")",
            "defdescription",
            "sme:defentity",
            "d",
            "expressions",
            ":expressions",
            "entities",
            ":name",
            "n",
            "m",
            "greater",
            "pressure",
            "\"s\"",
            "#|",
            "|#",
            ";",
            "\n",
            "'",
            "42",
            "-1.5",
        ];
        let mut state = 12345u64;
        for _ in 0..3000 {
            let mut text = String::new();
            for _ in 0..(state % 40) {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                text.push_str(tokens[(state >> 33) as usize % tokens.len()]);
                text.push(' ');
            }
            let v = Vocabulary::parse_vcb(VOCAB, "v").unwrap();
            let _ = parse_dgr(&text, "g.dgr", &v);
            let _ = Vocabulary::parse_vcb(&text, "g.vcb");
        }
    }

    #[test]
    fn random_descriptions_read_and_match_without_panics() {
        let v = Vocabulary::parse_vcb(
            "(defpredicate greater (a b) relation)\n(defpredicate pressure (a) function)\n\
             (defpredicate temperature (a) function)\n(defpredicate and (a b) logical :n-ary? t :commutative? t)",
            "v",
        )
        .unwrap();
        let preds = ["greater", "pressure", "temperature", "and", "cause"];
        let atoms = ["a", "b", "c", "n0", "n1", "n2", "n3", "n4", "n5"];
        let mut state = 99u64;
        let mut next = |n: usize| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as usize % n
        };
        let mut cases = Vec::new();
        for _ in 0..400 {
            let mut text = String::from("(defdescription d expressions (");
            for i in 0..(1 + next(6)) {
                let arity = 1 + next(3);
                let args: Vec<&str> = (0..arity).map(|_| atoms[next(atoms.len())]).collect();
                text.push_str(&format!(
                    "(({} {}) :name n{i})",
                    preds[next(preds.len())],
                    args.join(" ")
                ));
            }
            text.push_str("))");
            if let Ok(case) = parse_dgr(&text, "r.dgr", &v) {
                cases.push(case);
            }
        }
        assert!(
            cases.len() > 20,
            "only {} random descriptions were well-formed",
            cases.len()
        );
        for pair in cases.windows(2) {
            let m = crate::match_cases(&pair[0], &pair[1], &crate::SmeParams::default());
            assert!(m.mappings.iter().all(|x| x.score.is_finite()));
        }
    }

    #[test]
    fn long_chains_of_names_are_refused_not_overflowed() {
        let v = Vocabulary::default();
        let mut text = String::from("(defdescription d expressions (((p a) :name n0)\n");
        for i in 1..5000 {
            text.push_str(&format!("((p n{}) :name n{i})\n", i - 1));
        }
        text.push_str("))");
        let err = parse_dgr(&text, "d.dgr", &v).unwrap_err();
        assert!(err.to_string().contains("nest more than 400"), "{err}");
        // Listed last-first, every name is a forward reference.
        let mut reversed = String::from("(defdescription d expressions (");
        for i in (1..5000).rev() {
            reversed.push_str(&format!("((p n{}) :name n{i})\n", i - 1));
        }
        reversed.push_str("((p a) :name n0)))");
        let err = parse_dgr(&reversed, "d.dgr", &v).unwrap_err();
        assert!(err.to_string().contains("too deeply"), "{err}");
    }

    #[test]
    fn arity_mismatch_is_an_error_with_the_line() {
        let v = Vocabulary::parse_vcb(VOCAB, "v").unwrap();
        let err = parse_dgr(
            "(defdescription d expressions (\n\n((greater b) :name g)))",
            "d.dgr",
            &v,
        )
        .unwrap_err();
        assert_eq!(
            err.to_string(),
            "d.dgr:3:2: greater takes 2 argument(s) but (greater b) gives 1"
        );
    }
}
