//! `carvec watch`: the real binary watching real files. Each step edits a file and
//! polls (with a generous timeout, no timing asserted) until the output or the status
//! lines change; the watcher is killed at the end.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long one step may take at most: a debug build on a loaded machine.
const PATIENCE: Duration = Duration::from_secs(300);

/// A running `carvec watch` and what it printed on stderr so far.
struct Watcher {
    child: Child,
    err: Arc<Mutex<String>>,
}

impl Watcher {
    fn start(args: &[&str]) -> Watcher {
        let mut child = Command::new(env!("CARGO_BIN_EXE_carvec"))
            .arg("watch")
            .args(args)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("carvec runs");
        let err = Arc::new(Mutex::new(String::new()));
        let sink = Arc::clone(&err);
        let stderr = child.stderr.take().unwrap();
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                let mut s = sink.lock().unwrap();
                s.push_str(&line);
                s.push('\n');
            }
        });
        Watcher { child, err }
    }

    fn stderr(&self) -> String {
        self.err.lock().unwrap().clone()
    }

    /// Waits until `done(stderr)` holds; panics with what was printed after [`PATIENCE`].
    fn wait_for(&mut self, what: &str, done: impl Fn(&str) -> bool) {
        let start = Instant::now();
        while !done(&self.stderr()) {
            if let Ok(Some(status)) = self.child.try_wait() {
                panic!("watch stopped ({status}) before {what}:\n{}", self.stderr());
            }
            assert!(
                start.elapsed() < PATIENCE,
                "no {what} in time:\n{}",
                self.stderr()
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Watcher {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn count(text: &str, what: &str) -> usize {
    text.matches(what).count()
}

/// Replaces `path` as an editor that saves by renaming does.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("carve~");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

#[test]
fn watch_recompiles_on_every_save_and_prints_changed_diagnostics_once() {
    let dir = tempfile::tempdir().unwrap();
    let main = dir.path().join("board.carve");
    let part = dir.path().join("part.carve");
    let out = dir.path().join("board.traj");
    std::fs::write(
        &part,
        "pattern groove(y) {\n  cut line from (0, y) to (30, y)\n}\n",
    )
    .unwrap();
    // An unused variable: one warning (W0201) that stays while the program changes.
    let program = "units mm\nuse groove from \"part.carve\"\nlet unused = 1\ngroove(0)\n";
    std::fs::write(&main, program).unwrap();
    let mut w = Watcher::start(&[main.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    w.wait_for("the first build", |e| e.contains("watching"));
    let first = w.stderr();
    assert!(first.contains("[build 1] 1 warning: "), "{first}");
    assert!(first.contains("and 1 file it uses"), "{first}");
    assert_eq!(count(&first, "[W0201]"), 1, "the warning, printed: {first}");
    let traj = std::fs::read_to_string(&out).unwrap();

    // A second cut: the output changes, the warning is not printed again.
    save(&main, &format!("{program}groove(10)\n"));
    w.wait_for("a second build", |e| e.contains("2 cuts"));
    let e = w.stderr();
    assert!(e.contains("1 warning (as before): "), "{e}");
    assert_eq!(count(&e, "[W0201]"), 1, "not printed again: {e}");
    let second = std::fs::read_to_string(&out).unwrap();
    assert_ne!(traj, second, "the output was rewritten");

    // A mistake in the used file: printed, the last output kept.
    std::fs::write(
        &part,
        "pattern groove(y) {\n  cut line from (0, y) to (0, y)\n}\n",
    )
    .unwrap();
    w.wait_for("a build of the used file", |e| {
        e.contains("is kept as it was")
    });
    let e = w.stderr();
    assert!(e.contains("[E0302]"), "the new error is printed: {e}");
    assert!(e.contains("1 error: nothing written"), "{e}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), second);

    // Fixed again: compiles and writes; the warning is printed again (it changed:
    // the error went).
    std::fs::write(
        &part,
        "pattern groove(y) {\n  cut line from (0, y) to (26, y)\n}\n",
    )
    .unwrap();
    w.wait_for("a build after the fix", |e| {
        e.rsplit("[E0302]")
            .next()
            .is_some_and(|after| after.contains("1 warning: "))
    });
    let e = w.stderr();
    assert_eq!(count(&e, "[W0201]"), 2, "{e}");
    assert_ne!(std::fs::read_to_string(&out).unwrap(), second);
    // Every build said what it did, in order.
    let builds: Vec<usize> = e
        .lines()
        .filter_map(|l| l.strip_prefix("[build ")?.split(']').next()?.parse().ok())
        .collect();
    assert_eq!(builds, (1..=builds.len()).collect::<Vec<_>>(), "{e}");
}

#[test]
fn watch_redraws_a_preview() {
    let dir = tempfile::tempdir().unwrap();
    let main = dir.path().join("p.carve");
    let out = dir.path().join("p.svg");
    std::fs::write(&main, "units mm\ncut line from (0, 0) to (30, 0)\n").unwrap();
    let mut w = Watcher::start(&[main.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    w.wait_for("the first build", |e| e.contains("watching"));
    assert!(w.stderr().contains("[build 1] ok: "), "{}", w.stderr());
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("1 cut"), "{svg:.300}");
    std::fs::write(
        &main,
        "units mm\ncut line from (0, 0) to (30, 0)\ncut line from (0, 10) to (30, 10)\n",
    )
    .unwrap();
    w.wait_for("a redraw", |e| e.contains("preview of 2 cuts"));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("2 cuts"), "{svg:.300}");
}
