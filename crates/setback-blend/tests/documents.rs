//! Every catalog example, every corpus vertex and a fixed sample of the
//! property tests' random apexes builds the same exact document, bit for
//! bit, as `tests/documents.digest` records: per vertex the recipe that
//! built it (`-` for a refusal) and a digest of its exact JSON, the rule of
//! every control point and its report.
//!
//! The catalog runs with every test run; every vertex with `cargo test
//! --release -p setback-blend --test documents -- --ignored`. A change that
//! is meant to move control points re-records the digests with
//! `SETBACK_BLESS_DIGESTS=1` and that command; `SETBACK_DUMP_DIR=DIR` also
//! writes each vertex's text to `DIR/NAME.txt`, to compare two builds byte
//! for byte. The digests hold
//! for one platform's floating point (x86-64 here): `tan` and `powf`
//! may round differently elsewhere.

#[path = "support/apexes.rs"]
mod apexes;

use setback_blend::{catalog, BlendOptions, SetbackVertexBlend, VertexConfig};
use std::fmt::Write;

/// The file of digests, one `NAME recipe INDEX HEX` a line.
const DIGESTS: &str = "tests/documents.digest";

/// Random apexes per family in the sample.
const RANDOM_APEXES: usize = 6;

/// What is compared for one vertex: the recipe's index, and the exact JSON
/// and the construction's record, or the refusal.
fn describe(blend: Result<SetbackVertexBlend, setback_blend::BlendError>) -> (String, String) {
    let b = match blend {
        Ok(b) => b,
        Err(e) => return ("-".into(), format!("refused: {e}\n")),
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
    (b.recipe().0.to_string(), text)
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

/// The catalog's examples, by name, with their recipes and texts.
fn catalog_texts() -> Vec<(String, (String, String))> {
    catalog::examples()
        .into_iter()
        .map(|ex| {
            let name = format!("catalog-{}", ex.name);
            (name, describe(SetbackVertexBlend::new(&ex.config)))
        })
        .collect()
}

/// The other vertices of the comparison: the corpus (as built, and with
/// the paper's rules alone), the named apexes and the sampled random ones.
fn other_texts() -> Vec<(String, (String, String))> {
    let unchecked = BlendOptions {
        check_regularity: false,
    };
    let mut out = Vec::new();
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

/// One `NAME recipe INDEX HEX` line per vertex.
fn digest_lines(texts: &[(String, (String, String))]) -> Vec<String> {
    texts
        .iter()
        .map(|(name, (recipe, text))| format!("{name} recipe {recipe} {:016x}", fnv1a(text)))
        .collect()
}

/// Writes the texts to `SETBACK_DUMP_DIR`, if set.
fn dump(texts: &[(String, (String, String))]) {
    if let Ok(dir) = std::env::var("SETBACK_DUMP_DIR") {
        std::fs::create_dir_all(&dir).unwrap();
        for (name, (_, text)) in texts {
            std::fs::write(std::path::Path::new(&dir).join(format!("{name}.txt")), text).unwrap();
        }
    }
}

/// The recorded lines.
fn recorded() -> Vec<String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DIGESTS);
    let text = std::fs::read_to_string(path).expect("tests/documents.digest");
    text.lines().map(str::to_owned).collect()
}

/// The catalog alone, quick enough for every test run.
#[test]
fn catalog_examples_build_the_recorded_documents() {
    let texts = catalog_texts();
    dump(&texts);
    let recorded = recorded();
    let changed: Vec<String> = digest_lines(&texts)
        .into_iter()
        .filter(|line| !recorded.contains(line))
        .collect();
    assert!(changed.is_empty(), "changed documents: {changed:?}");
}

/// Every vertex: `cargo test --release -p setback-blend --test documents
/// -- --ignored` (a few minutes; `SETBACK_BLESS_DIGESTS=1` re-records).
#[test]
#[ignore]
fn every_vertex_builds_the_recorded_document() {
    let mut texts = catalog_texts();
    texts.extend(other_texts());
    dump(&texts);
    let lines = digest_lines(&texts);
    if std::env::var_os("SETBACK_BLESS_DIGESTS").is_some() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DIGESTS);
        std::fs::write(path, lines.join("\n") + "\n").unwrap();
        return;
    }
    let recorded = recorded();
    assert_eq!(
        lines.len(),
        recorded.len(),
        "a vertex was added or removed; re-record the digests"
    );
    let changed: Vec<&String> = lines
        .iter()
        .zip(&recorded)
        .filter(|(a, b)| a != b)
        .map(|(a, _)| a)
        .collect();
    assert!(changed.is_empty(), "changed documents: {changed:?}");
}
