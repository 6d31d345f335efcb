//! The service's counters, shown at `/metrics` in the Prometheus text format.

use std::fmt::Write;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Upper bounds of the event→action latency histogram, in seconds.
const BUCKETS: [f64; 12] = [
    0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0,
];

/// The counters.
pub struct Metrics {
    started: Instant,
    sessions_open: AtomicU64,
    sessions_opened: AtomicU64,
    events: AtomicU64,
    actions: AtomicU64,
    database_errors: AtomicU64,
    /// Per bucket (and one for +Inf), how many events took at most its bound.
    latency_buckets: [AtomicU64; BUCKETS.len() + 1],
    /// The sum of all latencies, in microseconds.
    latency_micros: AtomicU64,
}

impl Default for Metrics {
    fn default() -> Metrics {
        Metrics {
            started: Instant::now(),
            sessions_open: AtomicU64::new(0),
            sessions_opened: AtomicU64::new(0),
            events: AtomicU64::new(0),
            actions: AtomicU64::new(0),
            database_errors: AtomicU64::new(0),
            latency_buckets: Default::default(),
            latency_micros: AtomicU64::new(0),
        }
    }
}

impl Metrics {
    /// A session was opened.
    pub fn session_opened(&self) {
        self.sessions_open.fetch_add(1, Ordering::Relaxed);
        self.sessions_opened.fetch_add(1, Ordering::Relaxed);
    }

    /// A session was closed.
    pub fn session_closed(&self) {
        self.sessions_open.fetch_sub(1, Ordering::Relaxed);
    }

    /// An event was handled in `took`, giving `actions` actions.
    pub fn event(&self, took: Duration, actions: usize) {
        self.events.fetch_add(1, Ordering::Relaxed);
        self.actions.fetch_add(actions as u64, Ordering::Relaxed);
        let seconds = took.as_secs_f64();
        let bucket = BUCKETS
            .iter()
            .position(|&b| seconds <= b)
            .unwrap_or(BUCKETS.len());
        self.latency_buckets[bucket].fetch_add(1, Ordering::Relaxed);
        self.latency_micros
            .fetch_add(took.as_micros() as u64, Ordering::Relaxed);
    }

    /// The user database failed.
    pub fn database_error(&self) {
        self.database_errors.fetch_add(1, Ordering::Relaxed);
    }

    /// The counters in the Prometheus text exposition format.
    pub fn render(&self) -> String {
        let get = |c: &AtomicU64| c.load(Ordering::Relaxed);
        let events = get(&self.events);
        let uptime = self.started.elapsed().as_secs_f64().max(1e-9);
        let mut out = String::new();
        let mut metric = |name: &str, kind: &str, help: &str, value: String| {
            let _ = writeln!(
                out,
                "# HELP {name} {help}\n# TYPE {name} {kind}\n{name} {value}"
            );
        };
        metric(
            "candor_sessions_open",
            "gauge",
            "Sessions open now.",
            get(&self.sessions_open).to_string(),
        );
        metric(
            "candor_sessions_opened_total",
            "counter",
            "Sessions opened since the start.",
            get(&self.sessions_opened).to_string(),
        );
        metric(
            "candor_events_total",
            "counter",
            "Events handled.",
            events.to_string(),
        );
        metric(
            "candor_events_per_second",
            "gauge",
            "Events handled per second since the start.",
            format!("{:.3}", events as f64 / uptime),
        );
        metric(
            "candor_actions_total",
            "counter",
            "Actions sent.",
            get(&self.actions).to_string(),
        );
        metric(
            "candor_database_errors_total",
            "counter",
            "User database failures.",
            get(&self.database_errors).to_string(),
        );
        let name = "candor_event_latency_seconds";
        let _ = writeln!(
            out,
            "# HELP {name} Time from an event's arrival to its actions.\n# TYPE {name} histogram"
        );
        let mut cumulative = 0;
        for (n, bound) in BUCKETS.iter().enumerate() {
            cumulative += get(&self.latency_buckets[n]);
            let _ = writeln!(out, "{name}_bucket{{le=\"{bound}\"}} {cumulative}");
        }
        cumulative += get(&self.latency_buckets[BUCKETS.len()]);
        let _ = writeln!(out, "{name}_bucket{{le=\"+Inf\"}} {cumulative}");
        let _ = writeln!(
            out,
            "{name}_sum {:.6}",
            get(&self.latency_micros) as f64 / 1e6
        );
        let _ = writeln!(out, "{name}_count {cumulative}");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_histogram_is_cumulative_and_counts_every_event() {
        let metrics = Metrics::default();
        metrics.session_opened();
        metrics.event(Duration::from_micros(1500), 2);
        metrics.event(Duration::from_millis(30), 1);
        metrics.event(Duration::from_secs(9), 0);
        let text = metrics.render();
        assert!(text.contains("candor_sessions_open 1\n"), "{text}");
        assert!(text.contains("candor_events_total 3\n"), "{text}");
        assert!(
            text.contains("candor_event_latency_seconds_bucket{le=\"0.001\"} 0\n"),
            "{text}"
        );
        assert!(
            text.contains("candor_event_latency_seconds_bucket{le=\"0.002\"} 1\n"),
            "{text}"
        );
        assert!(
            text.contains("candor_event_latency_seconds_bucket{le=\"0.05\"} 2\n"),
            "{text}"
        );
        assert!(
            text.contains("candor_event_latency_seconds_bucket{le=\"+Inf\"} 3\n"),
            "{text}"
        );
        assert!(
            text.contains("candor_event_latency_seconds_count 3\n"),
            "{text}"
        );
    }
}
