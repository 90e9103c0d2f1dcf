//! Progress of runs, scans and sweeps on stderr, never on stdout (which
//! carries `--json`). On a terminal it is an indicatif bar; when stderr is a
//! file or a pipe (batch jobs, Slurm logs) it is a plain line at every 10 %
//! and at least every [`LINE_INTERVAL`] while the work advances:
//!
//! ```text
//! gallop run: 30 % (t = 90.00 / 300 s), 12 s elapsed, about 28 s left
//! sweep: 40 % (8 / 20), 61 s elapsed, about 92 s left
//! ```
//!
//! Nothing is written when asked to be quiet.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Positions of a bar over simulated time are counted in this many steps per
/// second of simulated time.
const TIME_RESOLUTION: f64 = 1000.0;

/// Longest wait between two plain lines while the work advances.
pub const LINE_INTERVAL: Duration = Duration::from_secs(60);

/// Progress on stderr; see the module docs.
#[derive(Debug)]
pub struct Progress {
    draw: Draw,
    /// Length in positions.
    total: u64,
    simulated_time: bool,
}

#[derive(Debug)]
enum Draw {
    Bar(ProgressBar),
    Lines(Mutex<Lines>),
    Hidden,
}

/// The state of the plain lines.
#[derive(Debug)]
struct Lines {
    label: String,
    position: u64,
    started: Instant,
    last_line: Instant,
    /// Position of the last line.
    last_position: u64,
    /// Tenths of the total reached by the last line.
    tenths: u64,
}

impl Lines {
    /// Whether a line is due at `position` (of `total`) at `now`: a new
    /// tenth reached, or [`LINE_INTERVAL`] gone since the last line and
    /// some progress since.
    fn due(&self, position: u64, total: u64, now: Instant) -> bool {
        tenths(position, total) > self.tenths
            || (position > self.last_position && now - self.last_line >= LINE_INTERVAL)
    }
}

/// Whole tenths of `total` that `position` has reached.
fn tenths(position: u64, total: u64) -> u64 {
    if total == 0 {
        10
    } else {
        (u128::from(position.min(total)) * 10 / u128::from(total)) as u64
    }
}

impl Progress {
    fn with_style(total: u64, label: &str, quiet: bool, template: &str) -> Self {
        let draw = if quiet {
            Draw::Hidden
        } else if std::io::stderr().is_terminal() {
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(template) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar.set_prefix(label.to_string());
            Draw::Bar(bar)
        } else {
            let now = Instant::now();
            Draw::Lines(Mutex::new(Lines {
                label: label.to_string(),
                position: 0,
                started: now,
                last_line: now,
                last_position: 0,
                tenths: 0,
            }))
        };
        Progress {
            draw,
            total,
            simulated_time: false,
        }
    }

    /// Progress over `total` items (cases of a sweep, wind speeds of a scan).
    pub fn new(total: u64, label: &str, quiet: bool) -> Self {
        Self::with_style(
            total,
            label,
            quiet,
            "{prefix} [{bar:30}] {pos}/{len} {msg} (eta {eta})",
        )
    }

    /// Progress over `duration` seconds of simulated time; advance it with
    /// [`set_time`](Self::set_time).
    pub fn simulated(duration: f64, label: &str, quiet: bool) -> Self {
        let total = (duration.max(0.0) * TIME_RESOLUTION).round() as u64;
        let mut p = Self::with_style(total, label, quiet, "{prefix} [{bar:30}] {msg} (eta {eta})");
        p.simulated_time = true;
        if let Draw::Bar(bar) = &p.draw {
            bar.set_message(format!("t = 0 / {duration} s"));
        }
        p
    }

    /// Moves a simulated-time progress to `t` seconds.
    pub fn set_time(&self, t: f64) {
        let position = ((t.max(0.0) * TIME_RESOLUTION).round() as u64).min(self.total);
        match &self.draw {
            Draw::Bar(bar) => {
                bar.set_position(position);
                if self.simulated_time {
                    bar.set_message(format!("t = {t:.2} / {} s", self.duration()));
                }
            }
            Draw::Lines(lines) => self.advance(lines, |_| position),
            Draw::Hidden => {}
        }
    }

    /// Advances an item progress by `n`.
    pub fn inc(&self, n: u64) {
        match &self.draw {
            Draw::Bar(bar) => bar.inc(n),
            Draw::Lines(lines) => self.advance(lines, |p| p.saturating_add(n).min(self.total)),
            Draw::Hidden => {}
        }
    }

    /// Whether nothing is written (quiet).
    pub fn is_hidden(&self) -> bool {
        match &self.draw {
            Draw::Bar(bar) => bar.is_hidden(),
            Draw::Lines(_) => false,
            Draw::Hidden => true,
        }
    }

    /// Removes the bar from the terminal (plain lines stay).
    pub fn finish(&self) {
        if let Draw::Bar(bar) = &self.draw {
            bar.finish_and_clear();
        }
    }

    /// s, the length of a simulated-time progress.
    fn duration(&self) -> f64 {
        self.total as f64 / TIME_RESOLUTION
    }

    /// Moves the plain lines to `to(position)` and prints one when due.
    fn advance(&self, lines: &Mutex<Lines>, to: impl FnOnce(u64) -> u64) {
        // A poisoned lock only means another thread panicked mid-update:
        // the counters are still usable.
        let mut l = lines.lock().unwrap_or_else(|e| e.into_inner());
        l.position = to(l.position).max(l.position);
        let now = Instant::now();
        if !l.due(l.position, self.total, now) {
            return;
        }
        let line = self.line(&l, now);
        l.tenths = tenths(l.position, self.total);
        l.last_line = now;
        l.last_position = l.position;
        eprintln!("{line}");
    }

    /// `label: 30 % (what), 12 s elapsed, about 28 s left`.
    fn line(&self, l: &Lines, now: Instant) -> String {
        let fraction = if self.total == 0 {
            1.0
        } else {
            l.position as f64 / self.total as f64
        };
        let what = if self.simulated_time {
            format!(
                "t = {:.2} / {} s",
                l.position as f64 / TIME_RESOLUTION,
                self.duration()
            )
        } else {
            format!("{} / {}", l.position, self.total)
        };
        let elapsed = (now - l.started).as_secs_f64();
        let left = if fraction > 0.0 && fraction < 1.0 {
            format!(
                ", about {} left",
                clock(elapsed * (1.0 - fraction) / fraction)
            )
        } else {
            String::new()
        };
        format!(
            "{}: {:.0} % ({what}), {} elapsed{left}",
            l.label,
            (100.0 * fraction).floor(),
            clock(elapsed)
        )
    }
}

/// `4.2 s`, `42 s`, `7 min 05 s`, `3 h 20 min`.
fn clock(seconds: f64) -> String {
    let whole = seconds.round() as u64;
    match whole {
        _ if seconds < 10.0 => format!("{seconds:.1} s"),
        0..60 => format!("{whole} s"),
        60..3600 => format!("{} min {:02} s", whole / 60, whole % 60),
        _ => format!("{} h {:02} min", whole / 3600, whole % 3600 / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lines() -> Lines {
        let now = Instant::now();
        Lines {
            label: "x".into(),
            position: 0,
            started: now,
            last_line: now,
            last_position: 0,
            tenths: 0,
        }
    }

    #[test]
    fn a_line_is_due_at_each_tenth_and_after_the_interval() {
        let l = lines();
        let now = l.last_line;
        assert!(!l.due(99, 1000, now), "9.9 % is not yet a tenth");
        assert!(l.due(100, 1000, now), "10 % is");
        assert!(!l.due(0, 1000, now + LINE_INTERVAL), "no progress, no line");
        assert!(l.due(1, 1000, now + LINE_INTERVAL), "a minute and progress");
        assert!(!l.due(1, 1000, now + LINE_INTERVAL / 2));
        assert_eq!(tenths(1000, 1000), 10);
        assert_eq!(tenths(5000, 1000), 10, "clamped");
        assert_eq!(tenths(u64::MAX, u64::MAX), 10, "no overflow");
    }

    #[test]
    fn clock_reads_as_a_person_would_write_it() {
        assert_eq!(clock(4.24), "4.2 s");
        assert_eq!(clock(42.4), "42 s");
        assert_eq!(clock(425.0), "7 min 05 s");
        assert_eq!(clock(12_000.0), "3 h 20 min");
    }
}
