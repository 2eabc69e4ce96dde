//! The table of hostile inputs (`setback-solid/tests/support/hostile_cases.rs`,
//! also driven through the library by `setback-solid/tests/hostile.rs`)
//! through `setback round FILE -r R [--setback D] [--params P.json]`: every
//! refusal exits with its row's status (2 bad input, 3 infeasible) and one
//! line `setback: error: ...` with the row's fragments (the place), and
//! writes nothing; every repaired input exits 0 with its warning as a note.

mod common;
#[path = "../../setback-solid/tests/support/hostile_cases.rs"]
mod hostile_cases;

use common::{setback_in, tmp};

#[test]
fn every_hostile_input_through_setback_round() {
    let mut failures = Vec::new();
    for case in hostile_cases::cases() {
        let dir = tmp();
        std::fs::write(dir.path().join(case.file), &case.bytes).unwrap();
        let mut args: Vec<String> = vec![
            "round".into(),
            case.file.into(),
            format!("--radius={}", case.radius),
            "-o".into(),
            "out.json".into(),
            "-o".into(),
            "out.stl".into(),
        ];
        if let Some(d) = case.setback {
            args.push(format!("--setback={d}"));
        }
        if let Some(p) = case.params {
            std::fs::write(dir.path().join("params.json"), p).unwrap();
            args.extend(["--params".into(), "params.json".into()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = setback_in(dir.path(), &args);
        let (code, stdout, stderr) = (run.code, run.stdout, run.stderr);
        let written = dir.path().join("out.json").exists() || dir.path().join("out.stl").exists();
        let mut wrong = Vec::new();
        if code != case.exit {
            wrong.push(format!("exit {code}, not {}", case.exit));
        }
        if let Some(flag) = case.flag {
            // Clap's own usage error, naming the flag.
            if !stderr.contains(flag) {
                wrong.push(format!("stderr does not name {flag}"));
            }
        } else if case.exit == 0 {
            // Repaired: each warning is a note; both files written.
            for s in case.says {
                if !stdout.contains(s) {
                    wrong.push(format!("stdout lacks {s:?}"));
                }
            }
            if !written {
                wrong.push("no output written".into());
            }
        } else {
            let lines: Vec<&str> = stderr.lines().collect();
            if lines.len() != 1 || !lines[0].starts_with("setback: error: ") {
                wrong.push("not one `setback: error:` line".into());
            }
            for s in case.says {
                let s = in_file_numbers(s, case.file);
                if !stderr.contains(&s) {
                    wrong.push(format!("stderr lacks {s:?}"));
                }
            }
            if written {
                wrong.push("wrote output although it failed".into());
            }
        }
        if !wrong.is_empty() {
            failures.push(format!(
                "{} (setback {}): {}\n    stdout: {stdout:?}\n    stderr: {stderr:?}",
                case.name,
                args.join(" "),
                wrong.join("; ")
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A library message fragment as `setback round` words it for `file`: OBJ
/// and STL polygons count from 1 there (the library counts from 0).
fn in_file_numbers(fragment: &str, file: &str) -> String {
    if !(file.ends_with(".obj") || file.ends_with(".stl")) {
        return fragment.to_string();
    }
    let mut out = String::new();
    let mut rest = fragment;
    while let Some(i) = rest.find("polygon ") {
        let (head, tail) = rest.split_at(i + "polygon ".len());
        out.push_str(head);
        let digits = tail.bytes().take_while(u8::is_ascii_digit).count();
        if let Ok(n) = tail[..digits].parse::<u32>() {
            out.push_str(&(n + 1).to_string());
        }
        rest = &tail[digits..];
    }
    out.push_str(rest);
    out
}

/// The exact-geometry corpus (`setback-blend/tests/corpus/geometry`, the
/// crashes the document fuzzer found among them) through `setback check`:
/// `ok-*` files pass (exit 0), `err-*` files are refused with exit 2 and
/// one line naming the file.
#[test]
fn the_geometry_corpus_through_setback_check() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../setback-blend/tests/corpus/geometry");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_str().unwrap().to_string();
        let run = setback_in(&dir, &["check", path.to_str().unwrap()]);
        let (code, stderr) = (run.code, run.stderr);
        if name.starts_with("ok-") {
            assert_eq!(code, 0, "{name}: {stderr}");
        } else {
            assert_eq!(code, 2, "{name}: {stderr}");
            let lines: Vec<&str> = stderr.lines().collect();
            assert_eq!(lines.len(), 1, "{name}: {stderr:?}");
            assert!(
                lines[0].starts_with("setback: error: ") && lines[0].contains(&name),
                "{name}: {stderr}"
            );
        }
        seen += 1;
    }
    assert!(seen >= 10, "{seen} files");
}
