//! Ctrl-C (SIGINT) ends every command with one line on stderr and exit
//! status 130: `modes` and `stability` at once, `run` at its next sample with
//! its files marked incomplete, `sweep` with its table holding the cases
//! done and those not run. Each test signals a child `gallop` process once
//! it is known to have installed its handler.

#![cfg(target_os = "linux")]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

mod cli_common;
use cli_common::three_span_case;

const MESSAGE: &str = "gallop: interrupted by the user (Ctrl-C)";

/// A `gallop` child with stderr read line by line on a thread.
struct Running {
    child: Child,
    lines: Receiver<String>,
    seen: Vec<String>,
}

impl Running {
    fn start(args: &[&str]) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_gallop"))
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stderr = child.stderr.take().unwrap();
        let (send, lines) = channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines() {
                if send.send(line.unwrap()).is_err() {
                    break;
                }
            }
        });
        Running {
            child,
            lines,
            seen: Vec::new(),
        }
    }

    /// Waits until the child catches SIGINT (bit 2 of `SigCgt` in
    /// /proc/PID/status): the handler is installed.
    fn wait_for_handler(&self) {
        let status = format!("/proc/{}/status", self.child.id());
        let deadline = Instant::now() + Duration::from_secs(60);
        while Instant::now() < deadline {
            let caught = std::fs::read_to_string(&status)
                .ok()
                .and_then(|s| {
                    let mask = s.lines().find_map(|l| l.strip_prefix("SigCgt:"))?;
                    u64::from_str_radix(mask.trim(), 16).ok()
                })
                .is_some_and(|mask| mask & (1 << (libc::SIGINT - 1)) != 0);
            if caught {
                return;
            }
            std::thread::sleep(Duration::from_millis(5));
        }
        panic!("the child never installed its SIGINT handler");
    }

    /// Waits for a stderr line starting with `start` (a progress line).
    fn wait_for_line(&mut self, start: &str) {
        loop {
            let line = self
                .lines
                .recv_timeout(Duration::from_secs(120))
                .unwrap_or_else(|_| panic!("no line `{start}…`; saw {:?}", self.seen));
            let found = line.starts_with(start);
            self.seen.push(line);
            if found {
                return;
            }
        }
    }

    /// Sends SIGINT; returns the exit status and every stderr line.
    fn interrupt(mut self) -> (Option<i32>, Vec<String>) {
        let pid = libc::pid_t::try_from(self.child.id()).unwrap();
        // SAFETY: kill(2) on the pid of our own, not yet reaped child.
        assert_eq!(unsafe { libc::kill(pid, libc::SIGINT) }, 0);
        let status = self.child.wait().unwrap();
        self.seen.extend(self.lines.iter());
        (status.code(), self.seen)
    }
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The one `gallop:` line of `lines` that is not a warning (the big mesh
/// warns of its memory), which must be the last.
fn message(lines: &[String]) -> &str {
    let ours: Vec<&String> = (lines.iter())
        .filter(|l| l.starts_with("gallop:") && !l.starts_with("gallop: warning:"))
        .collect();
    assert_eq!(ours.len(), 1, "one message line: {lines:?}");
    assert_eq!(Some(ours[0]), lines.last(), "{lines:?}");
    ours[0]
}

/// The shipped case at 100,000 elements per span: its statics, assembly and
/// modes take many seconds, so the signal lands inside them.
fn big(name: &str) -> (PathBuf, PathBuf) {
    three_span_case("cli_interrupt", name, |t| {
        t.replace("elements_per_span = 100", "elements_per_span = 100000")
    })
}

#[test]
fn modes_stops_at_once_with_one_line_and_130() {
    let (dir, path) = big("modes");
    let out = dir.join("modes.h5");
    let running = Running::start(&["modes", s(&path), "--out", s(&out)]);
    running.wait_for_handler();
    let (code, lines) = running.interrupt();
    assert_eq!(code, Some(130), "{lines:?}");
    assert_eq!(
        message(&lines),
        format!("{MESSAGE}; stopped at once, no result written")
    );
    assert!(!out.exists());
}

#[test]
fn stability_stops_at_once_with_one_line_and_130() {
    let (_, path) = big("stability");
    let running = Running::start(&["stability", s(&path), "--wind", "0:20:1"]);
    running.wait_for_handler();
    let (code, lines) = running.interrupt();
    assert_eq!(code, Some(130), "{lines:?}");
    assert!(message(&lines).starts_with(MESSAGE), "{lines:?}");
}

#[test]
fn run_stops_at_its_next_sample_and_marks_its_files_incomplete() {
    let (dir, path) = three_span_case("cli_interrupt", "run", |t| t);
    let csv = dir.join("csv");
    let mut running = Running::start(&["run", s(&path), "--csv", s(&csv)]);
    running.wait_for_line("gallop run: 10 %");
    let (code, lines) = running.interrupt();
    assert_eq!(code, Some(130), "{lines:?}");
    let m = message(&lines);
    assert!(m.starts_with(&format!("{MESSAGE}; stopped at t = ")), "{m}");
    assert!(m.ends_with("of 300 s; results written so far are marked incomplete"));
    assert!(csv.join("monitors.incomplete.csv").is_file());
    assert!(!csv.join("monitors.csv").exists());
}

#[test]
fn sweep_says_interrupted_with_cases_done_and_not_run() {
    let (dir, path) = three_span_case("cli_interrupt", "sweep", |t| t);
    let out = dir.join("table.csv");
    let mut running = Running::start(&[
        "sweep",
        s(&path),
        "--wind",
        "6:16:0.5",
        "--threads",
        "1",
        "--out",
        s(&out),
    ]);
    // A tenth of the 21 cases done: 3 cases, a line.
    running.wait_for_line("sweep: 14 %");
    let (code, lines) = running.interrupt();
    assert_eq!(code, Some(130), "{lines:?}");
    let m = message(&lines);
    let text = std::fs::read_to_string(&out).unwrap();
    let status: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(status.len(), 21);
    let count = |s: &str| status.iter().filter(|x| **x == s).count();
    let (ok, interrupted) = (count("ok"), count("interrupted"));
    assert_eq!(ok + interrupted, 21, "{status:?}");
    assert!(ok >= 3 && interrupted >= 1, "{status:?}");
    assert_eq!(
        m,
        format!(
            "{MESSAGE}; {ok} of 21 cases done (0 failed), {interrupted} not run (stopped or \
             not started); wrote {}",
            out.display()
        )
    );
}

/// Goal: a nonlinear run (issue 22) stops at its next step on Ctrl-C with
/// exit 130 and its files marked incomplete, none passing for a finished
/// run: the result file says incomplete (holding the steps written), the
/// CSV files carry the `.incomplete.csv` names. The run (the reference span
/// of `tests/reference`, 100 elements, dt 0.01 s, an hour simulated) is far
/// longer than the test waits: the signal comes once the result file is on
/// disk.
#[test]
fn nonlinear_run_stops_and_marks_its_files_incomplete() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_interrupt/nonlinear");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("case.toml");
    let text = include_str!("reference/span-300m.toml")
        .replace("elements_per_span = 200", "elements_per_span = 100")
        + "[solver]\ngeometry = \"nonlinear\"\ndt = 0.01\nduration = 3600.0\n\
           [initial]\nkind = \"velocity\"\namplitude = 0.5\n";
    std::fs::write(&path, text).unwrap();
    let (h5, csv) = (dir.join("run.h5"), dir.join("csv"));
    let running = Running::start(&["run", s(&path), "--out", s(&h5), "--csv", s(&csv)]);
    running.wait_for_handler();
    let deadline = Instant::now() + Duration::from_secs(120);
    while !h5.exists() {
        assert!(Instant::now() < deadline, "no result file");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(200));
    let (code, lines) = running.interrupt();
    assert_eq!(code, Some(130), "{lines:?}");
    let m = message(&lines);
    assert!(m.starts_with(&format!("{MESSAGE}; stopped at t = ")), "{m}");
    assert!(m.ends_with("of 3600 s; results written so far are marked incomplete"));
    let record = gallop::output::read_transient(&h5).unwrap();
    assert!(!record.complete, "the file must say incomplete");
    assert!(!record.time.is_empty() && record.last_time < 3600.0);
    for name in ["monitors", "span_tension", "support_reactions"] {
        assert!(
            csv.join(format!("{name}.incomplete.csv")).is_file(),
            "{name}"
        );
        assert!(!csv.join(format!("{name}.csv")).exists(), "{name}");
    }
}
