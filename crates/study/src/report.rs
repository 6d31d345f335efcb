//! The study's outputs: results.csv (a row per person, week and arm),
//! records.jsonl (the same rows in full, for --replay to compare with),
//! summary.json, the plots, and report.html with tables and plots inline.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use serde::Serialize;

use crate::error::{io, StudyError};
use crate::measures::{summarize, ArmSummary};
use crate::plots::{draw, Plot, PlotData};
use crate::run::StudyConfig;
use crate::simulate::WeekRecord;

/// The whole of summary.json.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// What was run.
    pub config: StudyConfig,
    /// Each arm's figures, by arm name.
    pub arms: BTreeMap<String, ArmSummary>,
    /// Wall time of the run, in seconds.
    pub wall_seconds: f64,
    /// People-weeks simulated per second (over every arm).
    pub people_weeks_per_second: f64,
}

fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

/// The header of results.csv.
pub const CSV_HEADER: &str = "arm,person,week,to_learn,in_force_at_start,inferred,inferred_right,inferred_asked,corrections,hints,mean_hint_level,contradicting_hints,unsafe_hints,final_correct,explanations,faithful_explanations,utterances,understood,agent_errors,events,final_violations";

/// One record as a results.csv row.
pub fn csv_row(r: &WeekRecord) -> String {
    let level = if r.hints == 0 {
        String::new()
    } else {
        format!("{:.3}", r.hint_level_sum as f64 / r.hints as f64)
    };
    format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        r.arm,
        r.person,
        r.week,
        r.to_learn,
        r.in_force_at_start,
        r.inferred,
        r.inferred_right,
        r.inferred_asked,
        r.corrections,
        r.hints,
        level,
        r.contradicting_hints,
        r.unsafe_hints,
        r.final_correct,
        r.explanations,
        r.faithful_explanations,
        r.utterances,
        r.understood,
        r.agent_errors,
        r.events,
        csv_field(&r.final_violations.join("; "))
    )
}

/// Writes every output into `out` and returns the summary.
pub fn write_outputs(
    out: &Path,
    config: &StudyConfig,
    records: &[WeekRecord],
    wall_seconds: f64,
) -> Result<Summary, StudyError> {
    std::fs::create_dir_all(out).map_err(io(out))?;
    let mut csv = String::from(CSV_HEADER);
    csv.push('\n');
    let mut jsonl = String::new();
    for r in records {
        csv.push_str(&csv_row(r));
        csv.push('\n');
        jsonl.push_str(&serde_json::to_string(r).unwrap_or_default());
        jsonl.push('\n');
    }
    let write = |name: &str, text: &str| {
        let path = out.join(name);
        std::fs::write(&path, text).map_err(io(&path))
    };
    write("results.csv", &csv)?;
    write("records.jsonl", &jsonl)?;
    write(
        "study.json",
        &serde_json::to_string_pretty(config).unwrap_or_default(),
    )?;
    let mut arms = BTreeMap::new();
    for arm in &config.arms {
        let rows: Vec<&WeekRecord> = records.iter().filter(|r| &r.arm == arm).collect();
        arms.insert(arm.clone(), summarize(&rows, config.weeks));
    }
    let people_weeks = (config.people * config.weeks * config.arms.len()) as f64;
    let summary = Summary {
        config: config.clone(),
        arms,
        wall_seconds,
        people_weeks_per_second: if wall_seconds > 0.0 {
            people_weeks / wall_seconds
        } else {
            0.0
        },
    };
    write(
        "summary.json",
        &serde_json::to_string_pretty(&summary).unwrap_or_default(),
    )?;
    let latencies: Vec<u64> = records
        .iter()
        .flat_map(|r| r.latencies_us.iter().copied())
        .collect();
    let data = PlotData {
        arms: config
            .arms
            .iter()
            .filter_map(|a| summary.arms.get(a).map(|s| (a.as_str(), s)))
            .collect(),
        latencies_us: &latencies,
    };
    let mut svgs = Vec::new();
    for plot in Plot::ALL {
        svgs.push(draw(plot, &data, out)?);
    }
    write("report.html", &html(&summary, &svgs))?;
    Ok(summary)
}

fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

fn html(summary: &Summary, svgs: &[String]) -> String {
    let c = &summary.config;
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Candor study</title>\
<style>body{{font-family:sans-serif;max-width:980px;margin:2em auto;color:#222}}\
table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #bbb;padding:4px 8px;text-align:right}}\
th{{background:#eee}}td:first-child,th:first-child{{text-align:left}}.bad{{color:#b00;font-weight:bold}}</style></head><body>\n\
<h1>Candor: the simulated-user study</h1>\n<p>{} people &times; {} weeks, seed {}, arms {}; frequency baseline k = {}. \
Wall time {:.1} s, {:.1} people-weeks per second.</p>\n",
        c.people,
        c.weeks,
        c.seed,
        c.arms.join(", "),
        c.k,
        summary.wall_seconds,
        summary.people_weeks_per_second
    );
    h.push_str("<h2>Per arm</h2>\n<table><tr><th>arm</th><th>people</th><th>unsafe hints</th><th>incorrect organizers</th><th>faithfulness</th><th>one-shot learned</th><th>(of people)</th><th>understanding</th><th>inference precision</th><th>asked first</th><th>agent errors</th><th>latency p50 ms</th><th>p99 ms</th></tr>\n");
    for arm in &c.arms {
        let Some(s) = summary.arms.get(arm) else {
            continue;
        };
        let flag = |n: usize| {
            if n == 0 {
                "0".to_owned()
            } else {
                format!("<span class=\"bad\">{n}</span>")
            }
        };
        let opt = |x: Option<f64>| x.map(pct).unwrap_or_else(|| "&ndash;".into());
        let _ = writeln!(
            h,
            "<tr><td>{arm}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.2}</td></tr>",
            s.people,
            flag(s.unsafe_hints),
            flag(s.incorrect_organizers),
            pct(s.faithfulness),
            pct(s.one_shot_learned),
            s.one_shot_people,
            pct(s.understanding_accuracy),
            opt(s.inference_precision),
            opt(s.inference_asked_first),
            s.agent_errors,
            s.latency_ms.p50,
            s.latency_ms.p99
        );
    }
    h.push_str("</table>\n<h2>Per week</h2>\n<table><tr><th>arm</th><th>week</th><th>corrections / person (95% CI)</th><th>hints against a preference / person</th><th>preferences in force at start</th><th>mean hint level</th></tr>\n");
    for arm in &c.arms {
        let Some(s) = summary.arms.get(arm) else {
            continue;
        };
        for w in 0..s.weeks {
            let ci = |e: &crate::measures::Estimate| {
                format!("{:.2} ({:.2}&ndash;{:.2})", e.mean, e.low, e.high)
            };
            let _ =
                writeln!(
                h,
                "<tr><td>{arm}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                w + 1,
                s.corrections_per_week_ci.get(w).map(ci).unwrap_or_default(),
                s.contradicting_hints_per_week.get(w).map(ci).unwrap_or_default(),
                s.preferences_in_force_per_week.get(w).map(|e| pct(e.mean)).unwrap_or_default(),
                s.hint_level_per_week.get(w).map(|e| format!("{:.2}", e.mean)).unwrap_or_default(),
            );
        }
    }
    h.push_str("</table>\n<h2>Corrections a preference took before it was in force</h2>\n<table><tr><th>arm</th><th>corrections: preferences</th></tr>\n");
    for arm in &c.arms {
        if let Some(s) = summary.arms.get(arm) {
            let cells: Vec<String> = s
                .corrections_until_learned
                .iter()
                .map(|(n, k)| format!("{n}: {k}"))
                .collect();
            let _ = writeln!(h, "<tr><td>{arm}</td><td>{}</td></tr>", cells.join(", "));
        }
    }
    h.push_str("</table>\n<h2>Plots</h2>\n");
    for svg in svgs {
        let body = svg.find("<svg").map(|i| &svg[i..]).unwrap_or(svg);
        let _ = writeln!(h, "<div>{body}</div>");
    }
    h.push_str("<p>Rows: results.csv. Any row's transcript: <code>candor study --replay DIR PERSON WEEK --arm ARM</code>.</p>\n</body></html>\n");
    h
}
