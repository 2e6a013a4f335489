//! Helpers of the binary's end-to-end tests (`tests/cli.rs`, `tests/cli_search.rs`,
//! `tests/determinism.rs`): running it, comparing two runs' files, and interrupting a run at
//! a known point.

use std::path::Path;
use std::process::Output;

/// Run the `meha-explore` binary with `args` in `cwd`; panics (with its stderr) unless it
/// succeeds.
pub fn run_ok(args: &[&str], cwd: &Path) -> Output {
    let r = crate::run_meha_explore(args, cwd);
    assert!(
        r.status.success(),
        "meha-explore {args:?}: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    r
}

/// `dir/summary.json` without its `run` object (threads and timings: the one part that
/// differs between two runs of the same file).
pub fn summary_sans_run(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("summary.json"))
        .unwrap_or_else(|e| panic!("{}/summary.json: {e}", dir.display()));
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("summary.json is JSON");
    v.as_object_mut()
        .expect("summary.json is an object")
        .remove("run");
    v
}

/// The runs in `a` and `b` are the same: each of `files` byte for byte, `summary.json` but
/// its `run` object, and the data of `report.html` (every figure and number the page shows;
/// its timings are outside it) where both directories have one.
pub fn assert_same_run(a: &Path, b: &Path, files: &[&str]) {
    for f in files {
        let read = |d: &Path| {
            std::fs::read(d.join(f)).unwrap_or_else(|e| panic!("{}/{f}: {e}", d.display()))
        };
        assert!(
            read(a) == read(b),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
    assert_eq!(summary_sans_run(a), summary_sans_run(b));
    let (ra, rb) = (crate::report_data(a), crate::report_data(b));
    assert!(
        ra.is_none() || rb.is_none() || ra == rb,
        "report.html data differs between {} and {}",
        a.display(),
        b.display()
    );
}

/// Start `meha-explore args` in `cwd` and send it `signal` (`"-INT"`, `"-TERM"`) once it has
/// written `out/summary.json`; returns its exit status.
///
/// Deterministic: a run writes its first `summary.json` (`"complete": false`) after
/// installing its signal handler and before its first design or generation. The process is
/// frozen (SIGSTOP) as soon as that file exists, the signal is queued and the process let go
/// on (SIGCONT), so the signal is handled before any work is done, on any machine. A run
/// that ended before it could be stopped fails the test instead of passing it.
#[cfg(unix)]
pub fn interrupt_at_first_summary(
    args: &[&str],
    cwd: &Path,
    out: &Path,
    signal: &str,
) -> std::process::ExitStatus {
    use std::process::Command;
    let mut child = Command::new(crate::meha_explore_bin())
        .args(args)
        .current_dir(cwd)
        .spawn()
        .expect("start meha-explore");
    let pid = child.id().to_string();
    let kill = |sig: &str| {
        let ok = Command::new("kill")
            .args([sig, &pid])
            .status()
            .expect("run kill")
            .success();
        assert!(ok, "kill {sig}");
    };
    while !out.join("summary.json").exists() {
        assert!(
            child.try_wait().expect("poll meha-explore").is_none(),
            "the run ended before writing its first summary"
        );
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    kill("-STOP");
    assert!(
        child.try_wait().expect("poll meha-explore").is_none(),
        "the run ended before it could be interrupted"
    );
    kill(signal);
    kill("-CONT");
    child.wait().expect("wait for meha-explore")
}
