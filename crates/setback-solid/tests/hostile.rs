//! The table of hostile inputs (`support/hostile_cases.rs`) through the
//! library: every file is read, built and rounded, and must give exactly
//! the error variant of its row, whose message names the place (line,
//! triangle and byte, polygon, vertex, edge or face); or be repaired with
//! the warning of its row and then round. Nothing panics.
//! `setback-cli/tests/hostile_cli.rs` drives the same table through
//! `setback round`.

#[path = "support/hostile_cases.rs"]
mod hostile_cases;

use hostile_cases::{cases, Outcome};

#[test]
fn every_hostile_input_gives_its_error() {
    let mut failures = Vec::new();
    for case in cases() {
        let outcome = case.run();
        let message = outcome.message();
        eprintln!("{:<42} {message}", case.name);
        let missing: Vec<&str> = case
            .says
            .iter()
            .copied()
            .filter(|s| !message.contains(s))
            .collect();
        if !(case.expect)(&outcome) || !missing.is_empty() {
            failures.push(format!(
                "{}: got {outcome:?}\n    message {message:?}\n    missing {missing:?}",
                case.name
            ));
        }
        // One line: the command line prints it after "setback: error: ".
        assert!(!message.contains('\n'), "{}: {message:?}", case.name);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Every stage is represented, and every refusal is a single sentence
/// that does not end in a stack of causes.
#[test]
fn the_table_covers_every_stage() {
    let outcomes: Vec<Outcome> = cases().iter().map(|c| c.run()).collect();
    let count = |f: fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
    assert!(count(|o| matches!(o, Outcome::Read(_))) >= 10);
    assert!(count(|o| matches!(o, Outcome::Build(_))) >= 10);
    assert!(count(|o| matches!(o, Outcome::Round(_))) >= 8);
    assert!(count(|o| matches!(o, Outcome::Rounded(w) if !w.is_empty())) >= 2);
}
