//! The look-up benchmark behind `bench/commonsense.sh`: imports a ConceptNet
//! file into the index and into a SQLite table (indexes on start and end, as
//! conceptnet-lite stores ConceptNet), then runs the same random look-ups
//! against both. One timed look-up is: the concept's key to its edges (the
//! fst, or SQLite's index on `start`), then for every out-edge its relation
//! name, its end concept's key and its weight, read as borrowed strings. The
//! import is timed from opening the file to the index file synced to disk.
//! `cargo run --release --features sqlite-bench --example commonsense_bench -- FILE WORKDIR [LOOKUPS]`

use std::error::Error;
use std::path::Path;
use std::time::{Duration, Instant};

use candor_commonsense::{
    import_conceptnet, ConceptId, ConceptUri, ImportOptions, Index, IndexBuilder,
};

// The allocator of the `candor` binary, whose import this times.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// A seeded generator, so both peers see the same concepts in the same order.
struct XorShift(u64);

impl XorShift {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 % n as u64) as usize
    }
}

/// The CPU time this process (all its threads) has used so far, from
/// /proc/self/stat (Linux; clock ticks of 1/100 s), so figures taken on a
/// busy machine can be read as work done rather than time waited.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after_name = stat.rsplit_once(')').map_or("", |(_, rest)| rest);
    let fields: Vec<&str> = after_name.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // utime and stime are the 14th and 15th fields; 11 and 12 after the name.
    (ticks(11) + ticks(12)) / 100.0
}

/// The machine's load average (1, 5, 15 minutes), so a figure taken while
/// something else ran can be told apart.
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

/// Latency percentiles of one peer, in nanoseconds.
struct Latency {
    p50: f64,
    p99: f64,
    mean: f64,
}

fn percentiles(mut samples: Vec<u64>) -> Latency {
    samples.sort_unstable();
    let at = |q: f64| samples[((samples.len() as f64 * q) as usize).min(samples.len() - 1)] as f64;
    Latency {
        p50: at(0.50),
        p99: at(0.99),
        mean: samples.iter().sum::<u64>() as f64 / samples.len() as f64,
    }
}

fn build_sqlite(input: &Path, db: &Path) -> Result<(u64, Duration), Box<dyn Error>> {
    let _ = std::fs::remove_file(db);
    let started = Instant::now();
    let mut conn = rusqlite::Connection::open(db)?;
    conn.execute_batch(
        "PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;
         CREATE TABLE edge (start TEXT NOT NULL, rel TEXT NOT NULL, end TEXT NOT NULL,
                            weight REAL NOT NULL, data TEXT NOT NULL);",
    )?;
    let text = std::fs::read_to_string(input)?;
    let tx = conn.transaction()?;
    let mut rows = 0u64;
    {
        let mut insert = tx.prepare("INSERT INTO edge VALUES (?1, ?2, ?3, ?4, ?5)")?;
        let (mut start_key, mut end_key) = (String::new(), String::new());
        for line in text.lines() {
            let c: Vec<&str> = line.split('\t').collect();
            let (Some(rel), Some(start), Some(end), Some(json)) =
                (c.get(1), c.get(2), c.get(3), c.get(4))
            else {
                continue;
            };
            let (Ok(start), Ok(end)) = (ConceptUri::parse(start), ConceptUri::parse(end)) else {
                continue;
            };
            start.write_key(&mut start_key);
            end.write_key(&mut end_key);
            let data: serde_json::Value = serde_json::from_str(json)?;
            let weight = data["weight"].as_f64().unwrap_or(1.0);
            insert.execute(rusqlite::params![
                start_key,
                rel.trim_start_matches("/r/"),
                end_key,
                weight,
                json
            ])?;
            rows += 1;
        }
    }
    tx.commit()?;
    conn.execute_batch(
        "CREATE INDEX edge_start ON edge(start); CREATE INDEX edge_end ON edge(end);",
    )?;
    Ok((rows, started.elapsed()))
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let (Some(input), Some(work)) = (args.next(), args.next()) else {
        return Err("usage: commonsense_bench FILE WORKDIR [LOOKUPS]".into());
    };
    let lookups: usize = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    let (input, work) = (Path::new(&input), Path::new(&work));
    std::fs::create_dir_all(work)?;
    println!("load average at start: {}", load_average());

    // Import into the index.
    let index_path = work.join("bench.idx");
    let started = Instant::now();
    let cpu_before = cpu_seconds();
    let mut builder = IndexBuilder::new();
    let options = ImportOptions {
        progress: false,
        ..ImportOptions::default()
    };
    let summary = import_conceptnet(input, &mut builder, &options)?;
    let parsed = started.elapsed();
    let stats = builder.write(&index_path)?;
    let import_time = started.elapsed();
    let import_cpu = cpu_seconds() - cpu_before;
    let index = Index::open(&index_path)?;
    let edges = stats.edges as f64;
    println!(
        "input: {} ({} edges, {} concepts)",
        input.display(),
        stats.edges,
        stats.concepts
    );
    println!(
        "index import: {:.2} s ({:.2} s parsing, {:.2} s writing) = {:.0} edges/s; {:.2} CPU s = {:.0} edges/CPU s; {} malformed",
        import_time.as_secs_f64(),
        parsed.as_secs_f64(),
        (import_time - parsed).as_secs_f64(),
        edges / import_time.as_secs_f64(),
        import_cpu,
        edges / import_cpu.max(0.01),
        summary.malformed
    );
    // Edge records + both CSR tables, without the concept names and pooled strings.
    let structure = stats.edges * (40 + 4) + stats.concepts * (4 + 4 + 8);
    println!(
        "index size: {} bytes = {:.1} bytes/edge; {:.1} bytes/edge without strings",
        stats.bytes,
        stats.bytes as f64 / edges,
        structure as f64 / edges
    );

    // The same random concepts for both peers, drawn from the index's own keys.
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let keys: Vec<String> = (0..lookups)
        .map(|_| {
            let id = ConceptId(rng.below(index.concept_count()) as u32);
            index.concept_key(id).map(str::to_string)
        })
        .collect::<Result<_, _>>()?;

    let mut found_index = 0usize;
    let mut samples = Vec::with_capacity(lookups);
    for key in &keys {
        let t = Instant::now();
        let concept = index.concept_by_key(key).ok_or("concept vanished")?;
        for edge in index.out_edges_iter(concept)? {
            let edge = edge?;
            let relation = index.relation_name(edge.relation)?;
            let end = index.concept_key(edge.end)?;
            found_index += relation.len() + end.len() + (edge.weight > 0.0) as usize;
        }
        samples.push(t.elapsed().as_nanos() as u64);
    }
    let ours = percentiles(samples);

    // The look-up's parts, to show where its time goes: each dependent read
    // of a random place in a file larger than the caches costs a cache and
    // a TLB miss, and each part below is a chain of such reads.
    let ids: Vec<ConceptId> = keys
        .iter()
        .map(|key| index.concept_by_key(key).ok_or("concept vanished"))
        .collect::<Result<_, _>>()?;
    let part = |read: &dyn Fn(usize) -> Result<usize, Box<dyn Error>>| {
        let mut samples = Vec::with_capacity(ids.len());
        let mut sink = 0usize;
        for i in 0..ids.len() {
            let t = Instant::now();
            sink = sink.wrapping_add(read(i)?);
            samples.push(t.elapsed().as_nanos() as u64);
        }
        std::hint::black_box(sink);
        Ok::<_, Box<dyn Error>>(percentiles(samples))
    };
    let key_to_concept = part(&|i| Ok(index.concept_by_key(&keys[i]).map_or(0, |c| c.0 as usize)))?;
    let concept_to_key = part(&|i| Ok(index.concept_key(ids[i])?.len()))?;
    let edge_records = part(&|i| {
        let mut sum = 0;
        for edge in index.out_edges_iter(ids[i])? {
            sum += edge?.end.0 as usize;
        }
        Ok(sum)
    })?;

    let db = work.join("bench.sqlite");
    let cpu_before = cpu_seconds();
    let (rows, sqlite_time) = build_sqlite(input, &db)?;
    let sqlite_cpu = cpu_seconds() - cpu_before;
    println!(
        "sqlite import: {:.2} s = {:.0} edges/s; {:.2} CPU s = {:.0} edges/CPU s ({rows} rows, indexes on start and end)",
        sqlite_time.as_secs_f64(),
        rows as f64 / sqlite_time.as_secs_f64(),
        sqlite_cpu,
        rows as f64 / sqlite_cpu.max(0.01)
    );
    let conn = rusqlite::Connection::open(&db)?;
    let mut query = conn.prepare("SELECT rel, end, weight FROM edge WHERE start = ?1")?;
    let mut found_sqlite = 0usize;
    let mut samples = Vec::with_capacity(lookups);
    for key in &keys {
        let t = Instant::now();
        let mut rows = query.query([key])?;
        while let Some(row) = rows.next()? {
            let relation = row.get_ref(0)?.as_str()?.len();
            let end = row.get_ref(1)?.as_str()?.len();
            let weight: f64 = row.get(2)?;
            found_sqlite += relation + end + (weight > 0.0) as usize;
        }
        samples.push(t.elapsed().as_nanos() as u64);
    }
    let theirs = percentiles(samples);
    if found_index != found_sqlite {
        return Err(format!("peers disagree: index {found_index}, sqlite {found_sqlite}").into());
    }

    println!("{lookups} random out-edge look-ups (same concepts, same answers; each: key -> edges -> relation, end key, weight):");
    println!(
        "  index : p50 {:.2} us  p99 {:.2} us  mean {:.2} us",
        ours.p50 / 1e3,
        ours.p99 / 1e3,
        ours.mean / 1e3
    );
    println!(
        "  sqlite: p50 {:.2} us  p99 {:.2} us  mean {:.2} us",
        theirs.p50 / 1e3,
        theirs.p99 / 1e3,
        theirs.mean / 1e3
    );
    println!(
        "  index parts, p50: key -> concept (fst) {:.2} us; concept -> key (2 reads) {:.2} us; concept -> out-edge records {:.2} us",
        key_to_concept.p50 / 1e3,
        concept_to_key.p50 / 1e3,
        edge_records.p50 / 1e3
    );
    println!(
        "  ratio (sqlite / index): p50 {:.1}x  p99 {:.1}x  mean {:.1}x",
        theirs.p50 / ours.p50,
        theirs.p99 / ours.p99,
        theirs.mean / ours.mean
    );
    println!(
        "  import ratio (index / sqlite edges/s): {:.1}x wall, {:.1}x CPU",
        sqlite_time.as_secs_f64() / import_time.as_secs_f64(),
        sqlite_cpu / import_cpu.max(0.01)
    );
    println!("load average at end: {}", load_average());
    Ok(())
}
