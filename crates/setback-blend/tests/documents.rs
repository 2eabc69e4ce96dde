//! Every catalog example, every corpus vertex and a fixed sample of the
//! property tests' random apexes builds the same exact document, bit for
//! bit, as `tests/documents.digest` records: a digest per vertex of its
//! exact JSON, the recipe and rule of every control point, and its report.
//!
//! A change that is meant to move control points re-records the digests
//! with `SETBACK_BLESS_DIGESTS=1 cargo test -p setback-blend --test
//! documents`; `SETBACK_DUMP_DIR=DIR` also writes each vertex's text to
//! `DIR/NAME.txt`, to compare two builds byte for byte. The digests hold
//! for one platform's floating point (x86-64 here): `tan` and `powf`
//! may round differently elsewhere.

#[path = "support/apexes.rs"]
mod apexes;

use setback_blend::{catalog, BlendOptions, SetbackVertexBlend, VertexConfig};
use std::fmt::Write;

/// The file of digests, one `NAME HEX` a line.
const DIGESTS: &str = "tests/documents.digest";

/// Random apexes per family in the sample.
const RANDOM_APEXES: usize = 6;

/// What is compared for one vertex: the exact JSON and the construction's
/// record, or the refusal.
fn describe(blend: Result<SetbackVertexBlend, setback_blend::BlendError>) -> String {
    let b = match blend {
        Ok(b) => b,
        Err(e) => return format!("refused: {e}\n"),
    };
    let mut text = String::new();
    writeln!(text, "face sides: {:?}", b.face_rule()).unwrap();
    writeln!(text, "spring reach: {:?}", b.spring_reach()).unwrap();
    writeln!(text, "mu: {:?}", b.effective_mu()).unwrap();
    writeln!(text, "rules: {:?}", b.rules()).unwrap();
    writeln!(text, "shared mismatch: {:?}", b.shared_mismatch()).unwrap();
    writeln!(text, "report: {:?}", b.report(16, 8)).unwrap();
    text.push_str(&b.to_document().to_json());
    text.push('\n');
    text
}

/// 64-bit FNV-1a: a digest that stays the same across Rust releases.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A small deterministic generator (SplitMix64), uniform in `lo..hi`.
struct Numbers(u64);

impl Numbers {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn list(&mut self, len: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..len).map(|_| self.next(lo, hi)).collect()
    }
}

/// Convex (`star` 1) and mixed apexes with the property tests' ranges.
fn random_apexes() -> Vec<(String, VertexConfig)> {
    let mut rng = Numbers(19);
    let mut out = Vec::new();
    for family in ["convex", "mixed"] {
        let mut found = 0;
        while found < RANDOM_APEXES {
            let n = rng.next(3.0, 25.0) as usize;
            let jitter = rng.list(24, -1.0, 1.0);
            let star = if family == "mixed" {
                rng.list(24, 0.4, 1.6)
            } else {
                vec![1.0]
            };
            let height = rng.next(0.3, 2.0);
            let radii = rng.list(1 + found % 5, 0.3, 1.5);
            let factor = rng.next(1.2, 3.0);
            let spread = rng.list(1 + found % 7, 1.0, 1.2);
            let runs = rng.list(1 + found % 3, 0.5, 2.0);
            let mu = rng.next(0.2, 0.5);
            let c = apexes::finish(
                apexes::apex(n, &jitter, &star, height),
                &radii,
                factor,
                &spread,
                &runs,
                mu,
            );
            if let Some(c) = c {
                out.push((format!("random-{family}-{found}-{n}-edges"), c));
                found += 1;
            }
        }
    }
    out
}

/// Every vertex of the comparison, by name, with its text.
fn texts() -> Vec<(String, String)> {
    let unchecked = BlendOptions {
        check_regularity: false,
    };
    let mut out = Vec::new();
    for ex in catalog::examples() {
        out.push((
            format!("catalog-{}", ex.name),
            describe(SetbackVertexBlend::new(&ex.config)),
        ));
    }
    for name in apexes::corpus_names() {
        let c = apexes::corpus_vertex(&name);
        let stem = name.trim_end_matches(".json");
        out.push((
            format!("corpus-{stem}"),
            describe(SetbackVertexBlend::new(&c)),
        ));
        out.push((
            format!("corpus-{stem}-unchecked"),
            describe(SetbackVertexBlend::with_options(&c, &unchecked)),
        ));
    }
    for (name, c) in apexes::named() {
        out.push((
            format!("named-{name}"),
            describe(SetbackVertexBlend::new(&c)),
        ));
    }
    for (name, c) in random_apexes() {
        out.push((name, describe(SetbackVertexBlend::new(&c))));
    }
    out
}

#[test]
fn every_vertex_builds_the_recorded_document() {
    let texts = texts();
    if let Ok(dir) = std::env::var("SETBACK_DUMP_DIR") {
        std::fs::create_dir_all(&dir).unwrap();
        for (name, text) in &texts {
            std::fs::write(std::path::Path::new(&dir).join(format!("{name}.txt")), text).unwrap();
        }
    }
    let digests: String = texts
        .iter()
        .map(|(name, text)| format!("{name} {:016x}\n", fnv1a(text)))
        .collect();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DIGESTS);
    if std::env::var_os("SETBACK_BLESS_DIGESTS").is_some() {
        std::fs::write(&path, &digests).unwrap();
        return;
    }
    let recorded = std::fs::read_to_string(&path).expect("tests/documents.digest");
    let changed: Vec<&str> = digests
        .lines()
        .zip(recorded.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a)
        .collect();
    assert_eq!(
        digests.lines().count(),
        recorded.lines().count(),
        "a vertex was added or removed; re-record the digests"
    );
    assert!(changed.is_empty(), "changed documents: {changed:?}");
}
