//! `candor commonsense import|lookup|path`: build a commonsense index and query it.

use std::error::Error;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use candor_commonsense::{
    import_bundled, import_conceptnet, import_wordnet, EdgeRef, ImportOptions, ImportSummary,
    Index, IndexBuilder, Languages,
};

/// The `candor commonsense` subcommands.
#[derive(clap::Subcommand)]
pub enum CommonsenseCommand {
    /// Build one index from ConceptNet dumps, WordNet and the bundled subset.
    Import {
        /// A ConceptNet 5 assertion file (.csv or .csv.gz); may be repeated.
        #[arg(long)]
        conceptnet: Vec<PathBuf>,
        /// A WordNet 3.0 database folder, such as /usr/share/wordnet.
        #[arg(long)]
        wordnet: Option<PathBuf>,
        /// Add the bundled subset (knowledge/commonsense/conceptnet-core.csv).
        #[arg(long)]
        bundled: bool,
        /// ConceptNet languages to keep, comma-separated, or `all`.
        #[arg(long, default_value = "en")]
        lang: String,
        /// The index file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// Show a concept's edges.
    Lookup {
        /// The index file.
        index: PathBuf,
        /// A concept: English text (`business day`) or a URI (`/c/en/pill/n`).
        concept: String,
        /// Only edges of this relation (`IsA`).
        #[arg(long)]
        rel: Option<String>,
        /// Edges that end at the concept instead of starting there.
        #[arg(long)]
        incoming: bool,
        /// Print JSON, one array of edges.
        #[arg(long)]
        json: bool,
    },
    /// Show the shortest path from one concept to another.
    Path {
        /// The index file.
        index: PathBuf,
        /// Where the path starts.
        a: String,
        /// Where it ends.
        b: String,
        /// The most edges the path may have.
        #[arg(long, default_value_t = 4)]
        max_len: usize,
        /// Follow only these relations (repeatable); all when absent.
        #[arg(long)]
        rel: Vec<String>,
    },
}

/// Runs one `candor commonsense` subcommand.
pub fn run(cmd: CommonsenseCommand) -> Result<(), Box<dyn Error>> {
    run_to(cmd, &mut std::io::stdout().lock())
}

/// Runs one subcommand, writing its answer to `out`.
fn run_to(cmd: CommonsenseCommand, out: &mut dyn Write) -> Result<(), Box<dyn Error>> {
    match cmd {
        CommonsenseCommand::Import {
            conceptnet,
            wordnet,
            bundled,
            lang,
            out: out_path,
        } => import(&conceptnet, wordnet, bundled, &lang, &out_path, out),
        CommonsenseCommand::Lookup {
            index,
            concept,
            rel,
            incoming,
            json,
        } => lookup(&index, &concept, rel.as_deref(), incoming, json, out),
        CommonsenseCommand::Path {
            index,
            a,
            b,
            max_len,
            rel,
        } => path(&index, &a, &b, max_len, &rel, out),
    }
}

fn import(
    conceptnet: &[PathBuf],
    wordnet: Option<PathBuf>,
    bundled: bool,
    lang: &str,
    index_path: &std::path::Path,
    out: &mut dyn Write,
) -> Result<(), Box<dyn Error>> {
    if conceptnet.is_empty() && wordnet.is_none() && !bundled {
        return Err("nothing to import: give --conceptnet FILE, --wordnet DIR or --bundled".into());
    }
    let languages = if lang == "all" {
        Languages::All
    } else {
        Languages::Only(lang.split(',').map(|l| l.trim().to_string()).collect())
    };
    let options = ImportOptions {
        languages,
        progress: true,
    };
    let started = Instant::now();
    let mut builder = IndexBuilder::new();
    let report = |summary: &ImportSummary| eprintln!("{summary}");
    for file in conceptnet {
        report(&import_conceptnet(file, &mut builder, &options)?);
    }
    if let Some(folder) = wordnet {
        report(&import_wordnet(&folder, &mut builder)?);
    }
    if bundled {
        report(&import_bundled(&mut builder)?);
    }
    let stats = builder.write(index_path)?;
    let seconds = started.elapsed().as_secs_f64();
    writeln!(
        out,
        "wrote {}: {} concepts, {} edges, {} relations, {} bytes ({:.1} bytes/edge) in {:.2} s ({:.0} edges/s)",
        index_path.display(),
        stats.concepts,
        stats.edges,
        stats.relations,
        stats.bytes,
        stats.bytes as f64 / stats.edges.max(1) as f64,
        seconds,
        stats.edges as f64 / seconds.max(1e-9),
    )?;
    Ok(())
}

fn open_concept(
    index: &Index,
    concept: &str,
) -> Result<candor_commonsense::ConceptId, Box<dyn Error>> {
    index
        .concept(concept)
        .ok_or_else(|| format!("concept {concept:?} is not in {}", index.file().display()).into())
}

fn lookup(
    path: &std::path::Path,
    concept: &str,
    rel: Option<&str>,
    incoming: bool,
    json: bool,
    out: &mut dyn Write,
) -> Result<(), Box<dyn Error>> {
    let index = Index::open(path)?;
    let id = open_concept(&index, concept)?;
    let edges = match (rel, incoming) {
        (None, false) => index.out_edges(id)?,
        (None, true) => index.in_edges(id)?,
        (Some(rel), _) => match index.relation(rel) {
            None => Vec::new(),
            Some(r) if incoming => index.in_edges_by(id, r)?,
            Some(r) => index.out_edges_by(id, r)?,
        },
    };
    if json {
        let rows = edges
            .iter()
            .map(|e| edge_json(&index, e))
            .collect::<Result<Vec<_>, _>>()?;
        writeln!(out, "{}", serde_json::to_string_pretty(&rows)?)?;
    } else {
        for edge in &edges {
            writeln!(out, "{}", edge_line(&index, edge)?)?;
        }
        if edges.is_empty() {
            eprintln!("no edges");
        }
    }
    Ok(())
}

fn edge_line(index: &Index, edge: &EdgeRef) -> Result<String, Box<dyn Error>> {
    let details = index.details(edge)?;
    let mut line = format!(
        "{} {} {}\t{}\t{}",
        index.concept_text(edge.start)?,
        index.relation_name(edge.relation)?,
        index.concept_text(edge.end)?,
        edge.weight_decimal(),
        details.label,
    );
    if let Some(text) = details.surface_text {
        line.push('\t');
        line.push_str(text);
    }
    Ok(line)
}

fn edge_json(index: &Index, edge: &EdgeRef) -> Result<serde_json::Value, Box<dyn Error>> {
    let details = index.details(edge)?;
    let sources: serde_json::Value = match details.sources {
        Some(raw) => serde_json::from_str(raw)?,
        None => serde_json::Value::Null,
    };
    Ok(serde_json::json!({
        "start": index.concept_key(edge.start)?,
        "start_pos": edge.start_pos.map(|p| p.code()),
        "relation": index.relation_name(edge.relation)?,
        "end": index.concept_key(edge.end)?,
        "end_pos": edge.end_pos.map(|p| p.code()),
        "weight": edge.weight_decimal(),
        "label": details.label,
        "dataset": details.dataset,
        "license": details.license,
        "sources": sources,
        "surfaceText": details.surface_text,
        "surfaceStart": details.surface_start,
        "surfaceEnd": details.surface_end,
    }))
}

fn path(
    path: &std::path::Path,
    a: &str,
    b: &str,
    max_len: usize,
    rel: &[String],
    out: &mut dyn Write,
) -> Result<(), Box<dyn Error>> {
    let index = Index::open(path)?;
    let from = open_concept(&index, a)?;
    let to = open_concept(&index, b)?;
    let relations: Vec<&str> = rel.iter().map(String::as_str).collect();
    let Some(found) = index.path(from, to, max_len, &relations)? else {
        return Err(format!("no path from {a:?} to {b:?} within {max_len} edges").into());
    };
    for edge in &found.edges {
        writeln!(out, "{}", edge_line(&index, edge)?)?;
    }
    writeln!(
        out,
        "{} edges, total weight {:.2}",
        found.edges.len(),
        found.weight
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs a subcommand and returns what it printed.
    fn output(cmd: CommonsenseCommand) -> Result<String, Box<dyn Error>> {
        let mut out = Vec::new();
        run_to(cmd, &mut out)?;
        Ok(String::from_utf8(out)?)
    }

    fn bundled_index(name: &str) -> PathBuf {
        let path =
            std::env::temp_dir().join(format!("candor-cs-cli-{}-{name}.idx", std::process::id()));
        let printed = output(CommonsenseCommand::Import {
            conceptnet: Vec::new(),
            wordnet: None,
            bundled: true,
            lang: "en".into(),
            out: path.clone(),
        })
        .unwrap();
        assert!(printed.starts_with("wrote "), "{printed}");
        path
    }

    #[test]
    fn lookup_prints_a_concepts_edges_by_relation() {
        let index = bundled_index("lookup");
        let printed = output(CommonsenseCommand::Lookup {
            index: index.clone(),
            concept: "Wednesday".into(),
            rel: Some("IsA".into()),
            incoming: false,
            json: false,
        })
        .unwrap();
        assert!(
            printed.contains("wednesday IsA weekday\t3.46\tConceptNet"),
            "{printed}"
        );
        assert!(!printed.contains("PartOf"));
        let json = output(CommonsenseCommand::Lookup {
            index: index.clone(),
            concept: "weekday".into(),
            rel: Some("IsA".into()),
            incoming: true,
            json: true,
        })
        .unwrap();
        let rows: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(rows.as_array().unwrap().len(), 5);
        assert_eq!(rows[0]["end"], "en/weekday");
        assert_eq!(rows[0]["label"], "ConceptNet");
        std::fs::remove_file(index).unwrap();
    }

    #[test]
    fn path_prints_each_hop_and_says_when_there_is_none() {
        let index = bundled_index("path");
        let printed = output(CommonsenseCommand::Path {
            index: index.clone(),
            a: "levodopa".into(),
            b: "medicine".into(),
            max_len: 4,
            rel: vec!["IsA".into()],
        })
        .unwrap();
        assert!(printed.contains("levodopa IsA medication"), "{printed}");
        assert!(printed.contains("2 edges"));
        let err = output(CommonsenseCommand::Path {
            index: index.clone(),
            a: "medicine".into(),
            b: "levodopa".into(),
            max_len: 4,
            rel: vec!["IsA".into()],
        })
        .unwrap_err();
        assert!(err.to_string().contains("no path"));
        std::fs::remove_file(index).unwrap();
    }

    #[test]
    fn mistakes_are_one_clear_error() {
        let err = output(CommonsenseCommand::Import {
            conceptnet: Vec::new(),
            wordnet: None,
            bundled: false,
            lang: "en".into(),
            out: PathBuf::from("unused.idx"),
        })
        .unwrap_err();
        assert!(err.to_string().contains("nothing to import"));
        let index = bundled_index("mistakes");
        let err = output(CommonsenseCommand::Lookup {
            index: index.clone(),
            concept: "zeppelin".into(),
            rel: None,
            incoming: false,
            json: false,
        })
        .unwrap_err();
        assert!(err.to_string().contains("\"zeppelin\" is not in"));
        std::fs::remove_file(index).unwrap();
    }
}
