//! Files, second round (issue 22): every writer replaces only regular
//! files, `report` and `suite --save` write only inside their folder and
//! never through a link, a full disk leaves no half-written report, and a
//! map that is a FIFO or a device is refused at once instead of waited on.

mod common;

use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{assert_refused, bin, evopath, scratch};

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo")
        .arg(path)
        .status()
        .is_ok_and(|s| s.success());
    assert!(ok, "mkfifo {}", path.display());
}

fn is_fifo(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_fifo())
}

/// Run the binary with `args`, killed if it has not ended within 20 s
/// (then the test fails: it waited on something).
fn evopath_within(args: &[&str]) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let until = Instant::now() + Duration::from_secs(20);
    while child.try_wait().expect("wait").is_none() {
        if Instant::now() > until {
            let _ = child.kill();
            let _ = child.wait();
            panic!("evopath {args:?} did not end within 20 s: it waits on the FIFO");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

#[test]
fn plot_and_import_never_replace_a_fifo() {
    let dir = scratch("fifo-out");
    let fifo = dir.join("out.svg");
    mkfifo(&fifo);
    let out = fifo.to_str().unwrap();
    let o = evopath_within(&["plot", "--map", "initial", "--out", out, "--force"]);
    assert_refused(&o, "a FIFO (named pipe), not a regular file");
    assert!(common::stderr(&o).contains(out), "names it");
    assert!(is_fifo(&fifo), "the FIFO is still there");
    let small = concat!(env!("CARGO_MANIFEST_DIR"), "/maps/movingai/small.map");
    let o = evopath_within(&["import", small, "--out", out, "--force"]);
    assert_refused(&o, "a FIFO (named pipe), not a regular file");
    assert!(is_fifo(&fifo));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_map_that_is_a_fifo_or_a_device_is_refused_at_once() {
    let dir = scratch("fifo-map");
    let fifo = dir.join("map.toml");
    mkfifo(&fifo);
    let o = evopath_within(&["run", "--map", fifo.to_str().unwrap()]);
    assert_refused(&o, "a FIFO (named pipe), not a regular file");
    let o = evopath_within(&["run", "--map", "/dev/zero"]);
    assert_refused(&o, "a character device, not a regular file");
    // The TUI's --map reads the same way (without a terminal it prints).
    let o = evopath_within(&["--map", fifo.to_str().unwrap()]);
    assert_refused(&o, "a FIFO (named pipe)");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn report_never_writes_through_a_link_in_its_folder() {
    let dir = scratch("report-links");
    let out = dir.join("rep");
    std::fs::create_dir(&out).unwrap();
    let outside = dir.join("outside.svg");
    std::os::unix::fs::symlink(&outside, out.join("paths-initial-ps.svg")).unwrap();
    let path = out.to_str().unwrap();
    for force in [false, true] {
        let mut args = vec!["report", "--out", path, "--seeds", "1"];
        if force {
            args.push("--force");
        }
        let o = evopath(&args);
        assert_refused(&o, "paths-initial-ps.svg is a symbolic link");
        assert!(!outside.exists(), "nothing made outside the folder");
    }
    // A README.md link with --force: its target is never replaced.
    std::fs::remove_file(out.join("paths-initial-ps.svg")).unwrap();
    let target = dir.join("mine.md");
    std::fs::write(&target, "mine").unwrap();
    std::os::unix::fs::symlink(&target, out.join("README.md")).unwrap();
    let o = evopath(&["report", "--out", path, "--seeds", "1", "--force"]);
    assert_refused(&o, "README.md is a symbolic link");
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "mine");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn report_asks_before_replacing_any_of_its_files() {
    let dir = scratch("report-figure");
    let out = dir.join("rep");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("convergence-initial.svg"), "mine").unwrap();
    let o = evopath(&["report", "--out", out.to_str().unwrap(), "--seeds", "1"]);
    assert_refused(&o, "convergence-initial.svg exists: pass --force");
    assert_eq!(
        std::fs::read_to_string(out.join("convergence-initial.svg")).unwrap(),
        "mine"
    );
    assert!(!out.join("README.md").exists(), "nothing written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn suite_save_never_writes_through_a_link() {
    let dir = scratch("suite-links");
    let out = dir.join("maps");
    std::fs::create_dir(&out).unwrap();
    let outside = dir.join("outside.toml");
    std::os::unix::fs::symlink(&outside, out.join("paper-001.toml")).unwrap();
    let o = evopath(&[
        "suite",
        "--maps",
        "2",
        "--seeds",
        "1",
        "--algo",
        "pso",
        "--save",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert_refused(&o, "paper-001.toml is a symbolic link");
    assert!(!outside.exists());
    assert!(!out.join("paper-000.toml").exists(), "all or nothing");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Whether this test may mount a small tmpfs in a mount namespace of its
/// own (root with `unshare`); else it says so and is skipped.
fn private_mounts() -> bool {
    let ok = Command::new("unshare")
        .args(["-m", "sh", "-c", "mount -t tmpfs -o size=4k tmpfs /mnt"])
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        eprintln!("skipped: no private tmpfs (needs root and unshare -m)");
    }
    ok
}

#[test]
fn a_full_disk_leaves_no_half_written_report() {
    if !private_mounts() {
        return;
    }
    let dir = scratch("report-full");
    let disk = dir.join("disk");
    std::fs::create_dir(&disk).unwrap();
    // The report's figures are several times 64 KiB: the disk fills up
    // part of the way through.
    let script = format!(
        "mount -t tmpfs -o size=64k tmpfs {d} && {bin} report --out {d}/rep --seeds 1; echo EXIT=$?; ls -A {d}; umount {d}",
        d = disk.display(),
        bin = env!("CARGO_BIN_EXE_evopath"),
    );
    let o = Command::new("unshare")
        .args(["-m", "sh", "-c", &script])
        .output()
        .unwrap();
    let stdout = common::stdout(&o);
    let stderr = common::stderr(&o);
    assert!(stdout.contains("EXIT=1"), "exit 1: {stdout} {stderr}");
    let rep = format!("{}/rep", disk.display());
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    let line = stderr.trim_end();
    assert!(line.starts_with(&format!("error: {rep}: ")), "{stderr}");
    assert!(line.contains("No space left on device"), "{stderr}");
    assert!(
        !line.contains(".evopath-"),
        "the temporary folder is not named: {line}"
    );
    // Nothing left on the disk: not the folder, not a temporary file.
    let listed: Vec<&str> = stdout.lines().filter(|l| !l.starts_with("EXIT=")).collect();
    assert!(listed.is_empty(), "left on the full disk: {listed:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
