//! Progress goes to stderr only: a bar on a terminal, a plain line at every
//! 10 % when stderr is a pipe or a file (batch jobs, Slurm logs), nothing
//! when quiet. Checked in child processes whose stderr is a pipe: this test
//! binary's own helper, and `gallop run` itself.

use gallop::cli::progress::Progress;
use std::process::{Command, Stdio};

mod cli_common;

const CHILD: &str = "child_draws_quiet_and_plain_progress";

/// Run by [`plain_lines_when_stderr_is_a_pipe`] in a child process.
#[test]
#[ignore = "a helper: plain_lines_when_stderr_is_a_pipe runs it in a child process"]
fn child_draws_quiet_and_plain_progress() {
    let quiet = Progress::simulated(10.0, "quiet run", true);
    let run = Progress::simulated(10.0, "plain run", false);
    let sweep = Progress::new(20, "plain sweep", false);
    for i in 0..=100 {
        quiet.set_time(f64::from(i) / 10.0);
        run.set_time(f64::from(i) / 10.0);
    }
    // Nothing new: backwards, NaN, beyond the end.
    run.set_time(3.0);
    run.set_time(f64::NAN);
    run.set_time(1e9);
    for _ in 0..25 {
        sweep.inc(1);
        quiet.inc(1);
    }
    for p in [&quiet, &run, &sweep] {
        p.finish();
    }
    println!(
        "HIDDEN quiet={} plain={}",
        quiet.is_hidden(),
        run.is_hidden()
    );
}

#[test]
fn plain_lines_when_stderr_is_a_pipe() {
    let o = Command::new(std::env::current_exe().expect("test binary"))
        .args(["--exact", CHILD, "--ignored", "--nocapture"])
        .stderr(Stdio::piped())
        .output()
        .expect("child runs");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stdout}{stderr}");
    assert!(
        stdout.contains("1 passed"),
        "the helper did not run: {stdout}"
    );
    assert!(stdout.contains("HIDDEN quiet=true plain=false"), "{stdout}");
    assert!(!stdout.contains("plain "), "progress on stdout: {stdout}");
    assert!(!stderr.contains("quiet"), "a quiet bar drew: {stderr}");
    assert!(
        !stderr.contains(['\r', '\x1b']),
        "terminal codes in a log: {stderr:?}"
    );
    let run: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("plain run:"))
        .collect();
    let sweep: Vec<&str> = (stderr.lines())
        .filter(|l| l.starts_with("plain sweep:"))
        .collect();
    assert_eq!(run.len(), 10, "{stderr}");
    assert_eq!(sweep.len(), 10, "{stderr}");
    for k in 1..=10 {
        let expected = format!("plain run: {} % (t = {k}.00 / 10 s), ", 10 * k);
        assert!(run[k - 1].starts_with(&expected), "{}", run[k - 1]);
        let expected = format!("plain sweep: {} % ({} / 20), ", 10 * k, 2 * k);
        assert!(sweep[k - 1].starts_with(&expected), "{}", sweep[k - 1]);
    }
    assert!(run[4].contains(" elapsed, about "), "{}", run[4]);
}

/// `gallop run` with its stderr a pipe: ten plain lines, none with --quiet
/// or --json.
#[test]
fn gallop_run_prints_plain_progress_into_a_pipe() {
    let (_, case) = cli_common::three_span_case("output_progress", "run", |t| {
        t.replace("duration = 300.0", "duration = 20.0")
    });
    let case = case.to_str().unwrap();
    let (code, stdout, stderr) = cli_common::gallop(&["run", case]);
    assert_eq!(code, 0, "{stderr}");
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("gallop run: "))
        .collect();
    assert_eq!(lines.len(), 10, "{stderr}");
    assert!(lines[9].starts_with("gallop run: 100 % (t = 20.00 / 20 s), "));
    assert!(!stdout.contains("gallop run: "), "{stdout}");
    for quiet in ["--quiet", "--json"] {
        let (code, _, stderr) = cli_common::gallop(&["run", case, quiet]);
        assert_eq!(code, 0, "{stderr}");
        assert!(!stderr.contains("gallop run: "), "{quiet}: {stderr}");
    }
}
