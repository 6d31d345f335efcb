//! `candor analogy`: structure mapping, retrieval and generalization over
//! cases written as SME description groups (`.dgr`) or `.krf` facts.

use std::path::{Path, PathBuf};

use candor_analogy::{
    explain_match, match_cases, read_dgr, Assimilation, Case, Library, MacFacParams, Mapping, Pool,
    SageParams, SmeParams, Vocabulary,
};
use clap::{Args, Subcommand};
use serde_json::json;

use crate::CmdResult;

/// The `analogy` subcommands.
#[derive(Subcommand)]
pub enum AnalogyCommand {
    /// Match a base case with a target and print each mapping's score, entity pairs and inferences.
    Map {
        /// The base case (.dgr or .krf).
        base: PathBuf,
        /// The target case (.dgr or .krf).
        target: PathBuf,
        /// Also print the kernels and every merge step (SME v4's greedy merge), to trace a mapping.
        #[arg(long)]
        explain_merge: bool,
        #[command(flatten)]
        common: Common,
    },
    /// Retrieve from a case library the cases a probe is most like (MAC/FAC).
    Retrieve {
        /// The probe case (.dgr or .krf).
        probe: PathBuf,
        /// Library cases, or folders of .dgr and .krf cases.
        #[arg(required = true)]
        library: Vec<PathBuf>,
        #[command(flatten)]
        common: Common,
    },
    /// Add cases to a SAGE generalization pool and print its generalizations.
    Generalize {
        /// The cases, in the order they arrive.
        #[arg(required = true)]
        cases: Vec<PathBuf>,
        /// A pool (.krf) to start from.
        #[arg(long)]
        pool: Option<PathBuf>,
        /// Where to write the resulting pool (.krf).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The normalized similarity at which a case joins a generalization.
        #[arg(long)]
        threshold: Option<f64>,
        /// Facts less probable than this are left out of the printed summaries.
        #[arg(long)]
        cutoff: Option<f64>,
        #[command(flatten)]
        common: Common,
    },
}

/// Options every `analogy` subcommand takes.
#[derive(Args)]
pub struct Common {
    /// A predicate vocabulary (.vcb); without one every predicate is a relation.
    #[arg(long)]
    vocab: Option<PathBuf>,
    /// The SME parameter set: default (SME v4's current values) or sme3b.
    #[arg(long, default_value = "default")]
    params: String,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

impl Common {
    fn vocabulary(&self) -> Result<Vocabulary, candor_analogy::AnalogyError> {
        match &self.vocab {
            Some(path) => Vocabulary::read_vcb(path),
            None => Ok(Vocabulary::default()),
        }
    }
}

/// Runs an `analogy` subcommand.
pub fn run(cmd: AnalogyCommand) -> CmdResult {
    match cmd {
        AnalogyCommand::Map {
            base,
            target,
            explain_merge,
            common,
        } => {
            let vocabulary = common.vocabulary()?;
            let params = SmeParams::named(&common.params)?;
            let base = read_case(&base, &vocabulary)?;
            let target = read_case(&target, &vocabulary)?;
            let (m, steps) = if explain_merge {
                explain_match(&base, &target, &params)
            } else {
                (match_cases(&base, &target, &params), Vec::new())
            };
            if common.json {
                let mut value = m.to_json();
                value["base"] = json!(base.name());
                value["target"] = json!(target.name());
                if explain_merge {
                    value["merge-steps"] = json!(steps);
                }
                println!("{}", serde_json::to_string_pretty(&value)?);
            } else {
                for step in &steps {
                    println!("{step}");
                }
                println!(
                    "{} -> {}: {} match hypotheses, {} kernels, {} mapping(s)",
                    base.name(),
                    target.name(),
                    m.hypothesis_count,
                    m.kernel_count,
                    m.mappings.len()
                );
                for (i, mapping) in m.mappings.iter().enumerate() {
                    print_mapping(i + 1, mapping);
                }
            }
            Ok(())
        }
        AnalogyCommand::Retrieve {
            probe,
            library,
            common,
        } => {
            let vocabulary = common.vocabulary()?;
            let params = MacFacParams {
                sme: SmeParams::named(&common.params)?,
                ..MacFacParams::default()
            };
            let probe = read_case(&probe, &vocabulary)?;
            let mut cases = Library::new(&params.ubiquitous);
            for path in case_files(&library)? {
                cases.add(read_case(&path, &vocabulary)?);
            }
            let found = cases.retrieve(&probe, &params);
            let name = |i: usize| cases.case(i).map_or("?", Case::name).to_owned();
            if common.json {
                let value = json!({
                    "probe": probe.name(),
                    "library-size": cases.len(),
                    "mac": found.candidates.iter().map(|&(i, s)| json!({"case": name(i), "content-score": s})).collect::<Vec<_>>(),
                    "remindings": found.remindings.iter().map(|r| {
                        let mut v = r.comparison.to_json();
                        v["case"] = json!(name(r.case));
                        v["content-score"] = json!(r.mac_score);
                        v
                    }).collect::<Vec<_>>(),
                });
                println!("{}", serde_json::to_string_pretty(&value)?);
            } else {
                println!("{}: {} case(s) in the library", probe.name(), cases.len());
                for &(i, s) in &found.candidates {
                    println!("  MAC {:<24} content {s:.4}", name(i));
                }
                for r in &found.remindings {
                    if let Some(best) = r.comparison.best() {
                        println!(
                            "FAC {}: score {:.4}, normalized {:.4}",
                            name(r.case),
                            best.score,
                            best.normalized
                        );
                        print_mapping(1, best);
                    }
                }
            }
            Ok(())
        }
        AnalogyCommand::Generalize {
            cases,
            pool,
            out,
            threshold,
            cutoff,
            common,
        } => {
            let vocabulary = common.vocabulary()?;
            let sme = SmeParams::named(&common.params)?;
            let mut pool = match &pool {
                Some(path) if path.exists() => Pool::read_krf(path, sme, vocabulary.clone())?,
                _ => {
                    let name = out
                        .as_deref()
                        .and_then(Path::file_stem)
                        .map_or("pool".to_owned(), |s| s.to_string_lossy().into_owned());
                    Pool::new(
                        &name,
                        SageParams {
                            sme,
                            ..SageParams::default()
                        },
                        vocabulary.clone(),
                    )
                }
            };
            let mut params = pool.params().clone();
            if let Some(t) = threshold {
                params.assimilation_threshold = t;
            }
            if let Some(c) = cutoff {
                params.probability_cutoff = c;
            }
            pool.set_params(params);
            let mut events = Vec::new();
            for path in case_files(&cases)? {
                let case = read_case(&path, &vocabulary)?;
                let name = case.name().to_owned();
                events.push((name, pool.add(case)?));
            }
            if let Some(path) = &out {
                pool.write_krf(path)?;
            }
            let cutoff = pool.params().probability_cutoff;
            if common.json {
                let value = json!({
                    "events": events.iter().map(|(n, a)| json!({"case": n, "result": assimilation_text(a)})).collect::<Vec<_>>(),
                    "generalizations": pool.generalizations().iter().map(|g| json!({
                        "name": g.name(),
                        "size": g.size(),
                        "facts": g.summary(cutoff).iter().map(|(t, p)| json!({"fact": t.to_string(), "probability": p})).collect::<Vec<_>>(),
                    })).collect::<Vec<_>>(),
                    "examples": pool.examples().iter().map(|e| e.name().to_owned()).collect::<Vec<_>>(),
                });
                println!("{}", serde_json::to_string_pretty(&value)?);
            } else {
                for (name, a) in &events {
                    println!("{name}: {}", assimilation_text(a));
                }
                for g in pool.generalizations() {
                    println!("generalization {} of {} case(s):", g.name(), g.size());
                    for (fact, p) in g.summary(cutoff) {
                        println!("  {p:.3} {fact}");
                    }
                }
                for e in pool.examples() {
                    println!("example {}", e.name());
                }
            }
            Ok(())
        }
    }
}

fn assimilation_text(a: &Assimilation) -> String {
    match a {
        Assimilation::Joined {
            generalization,
            similarity,
        } => {
            format!("joined {generalization} (similarity {similarity:.4})")
        }
        Assimilation::Formed {
            generalization,
            example,
            similarity,
        } => {
            format!("formed {generalization} with {example} (similarity {similarity:.4})")
        }
        Assimilation::Kept {
            best_similarity: Some(s),
        } => format!("kept as an example (best similarity {s:.4})"),
        Assimilation::Kept {
            best_similarity: None,
        } => "kept as an example (the pool was empty)".into(),
    }
}

fn print_mapping(index: usize, mapping: &Mapping) {
    println!(
        "mapping {index}: score {:.6}, normalized {:.4}, {} hypotheses",
        mapping.score, mapping.normalized, mapping.hypothesis_count
    );
    for (b, t) in &mapping.entity_pairs {
        println!("  {b} <-> {t}");
    }
    for ci in &mapping.candidate_inferences {
        println!("  infer {ci}");
    }
}

/// Reads a case by its extension: `.dgr` description groups, otherwise `.krf` facts.
fn read_case(path: &Path, vocabulary: &Vocabulary) -> Result<Case, candor_analogy::AnalogyError> {
    let case = if path.extension().is_some_and(|e| e == "dgr") {
        read_dgr(path, vocabulary)?
    } else {
        Case::read_krf(path, vocabulary)?
    };
    for warning in case.warnings() {
        eprintln!("candor: warning: {warning}");
    }
    Ok(case)
}

/// The case files named, with folders expanded to their .dgr and .krf files in name order.
fn case_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    for path in paths {
        if path.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "dgr" || e == "krf"))
                .collect();
            found.sort();
            out.extend(found);
        } else {
            out.push(path.clone());
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_files_expand_folders() {
        let dir = std::env::temp_dir().join(format!("candor-analogy-cli-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("b.krf"), "(p a)").unwrap();
        std::fs::write(dir.join("a.dgr"), "").unwrap();
        std::fs::write(dir.join("notes.txt"), "").unwrap();
        let files = case_files(std::slice::from_ref(&dir)).unwrap();
        assert_eq!(files, [dir.join("a.dgr"), dir.join("b.krf")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
