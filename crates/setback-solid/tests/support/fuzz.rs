//! Running a structured fuzz target as a test: a fixed seed and a case
//! budget for CI, both overridable (`PROPTEST_CASES=2000`,
//! `PROPTEST_RNG_SEED=7`), and a tally of the outcomes printed at the end
//! (`cargo test ... -- --nocapture` shows it), with the slowest case's
//! time for information. No test asserts on wall time: a case that does not
//! return is a test that does not end.
//!
//! Shared by the fuzz tests of several crates (`#[path]`-included).

#![allow(dead_code)]

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::ops::Range;
use std::time::{Duration, Instant};

/// The seed used unless `PROPTEST_RNG_SEED` is set.
pub const SEED: u64 = 0x5e7b_ac6b;

/// `ci_cases` cases and the fixed seed, unless the environment says otherwise.
pub fn config(ci_cases: u32) -> Config {
    let env = Config::default(); // reads PROPTEST_CASES, PROPTEST_RNG_SEED
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            env.cases
        } else {
            ci_cases
        },
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            env.rng_seed
        } else {
            RngSeed::Fixed(SEED)
        },
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..env
    }
}

/// Runs `test` on `config(ci_cases).cases` inputs from `strategy`. `test`
/// returns a label for the outcome (`"ok"`, `"refused: line"`, ...); the
/// count of each label is printed. Panics with the (shrunk) failing input.
pub fn fuzz<S>(
    name: &str,
    ci_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<String, TestCaseError>,
) -> BTreeMap<String, usize>
where
    S: Strategy,
    S::Value: Debug,
{
    let config = config(ci_cases);
    let cases = config.cases;
    let mut runner = TestRunner::new(config);
    let tally = RefCell::new(BTreeMap::<String, usize>::new());
    let slowest = RefCell::new(Duration::ZERO);
    let start = Instant::now();
    let result = runner.run(&strategy, |input| {
        let t = Instant::now();
        let label = test(input)?;
        let took = t.elapsed();
        let mut s = slowest.borrow_mut();
        *s = (*s).max(took);
        *tally.borrow_mut().entry(label).or_default() += 1;
        Ok(())
    });
    let tally = tally.into_inner();
    eprintln!(
        "{name}: {} inputs ({cases} asked) in {:.1} s, slowest {:.3} s: {tally:?}",
        tally.values().sum::<usize>(),
        start.elapsed().as_secs_f64(),
        slowest.into_inner().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    tally
}

/// [`fuzz`] over damaged seed inputs: each case takes one of `seeds`,
/// applies a run of `edits` (as many as the range allows) from `edit` in
/// order with `apply`, and hands the result to `test`.
pub fn fuzz_edits<T, E>(
    name: &str,
    ci_cases: u32,
    seeds: &[T],
    edit: impl Strategy<Value = E>,
    edits: Range<usize>,
    apply: impl Fn(&mut T, &E),
    test: impl Fn(&T) -> Result<String, TestCaseError>,
) -> BTreeMap<String, usize>
where
    T: Clone,
    E: Debug,
{
    let strategy = (0..seeds.len(), proptest::collection::vec(edit, edits));
    fuzz(name, ci_cases, strategy, |(i, run)| {
        let mut input = seeds[i].clone();
        for e in &run {
            apply(&mut input, e);
        }
        test(&input)
    })
}

/// A short label for an error: its `Debug` variant name.
pub fn variant(e: &impl Debug) -> String {
    let text = format!("{e:?}");
    let end = text
        .find(|c: char| !c.is_alphanumeric() && c != '_')
        .unwrap_or(text.len());
    text[..end].to_string()
}
