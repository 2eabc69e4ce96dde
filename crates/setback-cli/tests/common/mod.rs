//! Running the `setback` binary from integration tests.
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

/// What a run left: exit status and both streams.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

pub fn setback_in(dir: &Path, args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_setback"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    Run {
        code: out.status.code().expect("no signal"),
        // Lossy: messages may quote bytes of a hostile input.
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

pub fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary folder")
}

/// Runs and expects success.
pub fn ok(dir: &Path, args: &[&str]) -> Run {
    let r = setback_in(dir, args);
    assert_eq!(
        r.code, 0,
        "setback {args:?}\nstdout: {}\nstderr: {}",
        r.stdout, r.stderr
    );
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    r
}

/// Runs and expects exit `code` with one error line containing every
/// `needle`, and no file written.
pub fn fails(dir: &Path, args: &[&str], code: i32, needles: &[&str]) -> Run {
    let before = files(dir);
    let r = setback_in(dir, args);
    assert_eq!(
        r.code, code,
        "setback {args:?}\nstdout: {}\nstderr: {}",
        r.stdout, r.stderr
    );
    let lines: Vec<&str> = r.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {:?}", r.stderr);
    assert!(lines[0].starts_with("setback: error: "), "{}", lines[0]);
    for needle in needles {
        assert!(
            lines[0].contains(needle),
            "{needle:?} not in {:?}",
            lines[0]
        );
    }
    assert!(!r.stderr.contains("panicked") && !r.stderr.contains("backtrace"));
    assert_eq!(files(dir), before, "nothing written by {args:?}");
    r
}

/// The names in folder `dir`, sorted.
pub fn files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A file's bytes, or a panic naming it.
pub fn read(path: impl AsRef<Path>) -> Vec<u8> {
    std::fs::read(path.as_ref()).unwrap_or_else(|e| panic!("{}: {e}", path.as_ref().display()))
}

/// The triangle count of a binary STL, checked against its length.
pub fn stl_triangles(bytes: &[u8]) -> usize {
    assert!(bytes.len() >= 84);
    let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 84 + 50 * count, "STL length matches its count");
    count
}
