//! Structured fuzzing of the polygon readers (OBJ, OFF, STL ASCII and
//! binary) and of the solid builder on what they accept. The unit tests in
//! `src/read.rs` throw random bytes, tokens and byte edits at small files;
//! here the edits know the formats: numbers swapped for hostile ones (NaN,
//! 1e400, 2^32, ...), lines dropped, repeated and swapped, and headers that
//! lie about their counts, on files of real shapes (Menger sponge, plate
//! with post, hollow cube, random hulls, polycubes, a star pyramid).
//!
//! Properties: no panic, no hang, at most a small multiple of the file in
//! peak heap; an accepted file writes back (OBJ, OFF) to the same soup; an
//! accepted solid is a closed orientable surface with positive volume.
//!
//! A long run:
//! `PROPTEST_CASES=2000 cargo test -p setback-solid --test fuzz_readers -- --nocapture`.

#[path = "support/alloc_meter.rs"]
mod alloc_meter;
#[path = "support/fuzz.rs"]
mod fuzz;

use glam::{DVec2, DVec3};
use proptest::prelude::*;
use setback_solid::{read_bytes, shapes, stl, Format, PolygonSoup, ReadError, Solid};

/// The shapes the files are made of.
fn shapes() -> Vec<PolygonSoup> {
    let star: Vec<DVec2> = (0..10)
        .map(|i| DVec2::from_angle(std::f64::consts::TAU * i as f64 / 10.0) * [2.0, 0.8][i % 2])
        .collect();
    vec![
        shapes::menger_sponge(1),
        shapes::plate_with_post(4.0, 1.0, 2.0, 3.0),
        shapes::hollow_cube(3.0, 1.0),
        shapes::random_convex_polytope(30, 7),
        shapes::polycube(&[[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]]),
        shapes::pyramid(&star, DVec3::new(0.1, -0.2, 1.3)),
        shapes::box_grid(2, 1.0, 0.5).translated(DVec3::splat(1e6)),
    ]
}

/// Every shape in every format.
fn files() -> Vec<(Format, Vec<u8>)> {
    shapes()
        .iter()
        .flat_map(|s| {
            [
                (Format::Obj, s.to_obj_string().into_bytes()),
                (Format::Off, s.to_off_string().into_bytes()),
                (Format::Stl, s.to_stl_ascii().into_bytes()),
                (Format::Stl, s.to_stl_binary()),
            ]
        })
        .collect()
}

/// Numbers and indices that readers must refuse or survive.
const HOSTILE_TOKENS: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "1e400",
    "-1e400",
    "1e-400",
    "-0",
    "0",
    "-1",
    "1e308",
    "0x10",
    "1_000",
    "1,5",
    "4294967295",
    "4294967296",
    "-4294967296",
    "9223372036854775808",
    "99999999999999999999",
    "3",
    "4",
    "",
    "#",
    "\\",
    "f",
    "v",
    "facet",
    "endloop",
    "vertex",
];

/// One edit of a text file, at its lines and whitespace-separated tokens.
#[derive(Clone, Debug)]
enum TextEdit {
    /// Replace token `at` (counted over the file) with a hostile one.
    Token { at: usize, with: usize },
    /// Drop line `at`.
    DropLine { at: usize },
    /// Repeat line `at`.
    RepeatLine { at: usize },
    /// Swap lines `a` and `b`.
    SwapLines { a: usize, b: usize },
    /// Change the number at token `at` by a factor (header counts, indices,
    /// coordinates).
    Scale { at: usize, factor: i64 },
}

fn text_edit() -> impl Strategy<Value = TextEdit> {
    prop_oneof![
        4 => (any::<usize>(), 0..HOSTILE_TOKENS.len()).prop_map(|(at, with)| TextEdit::Token { at, with }),
        2 => any::<usize>().prop_map(|at| TextEdit::DropLine { at }),
        2 => any::<usize>().prop_map(|at| TextEdit::RepeatLine { at }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| TextEdit::SwapLines { a, b }),
        2 => (any::<usize>(), prop::sample::select(vec![0i64, -1, 2, 1000, 1_000_000_000]))
            .prop_map(|(at, factor)| TextEdit::Scale { at, factor }),
    ]
}

fn apply_text(text: &str, e: &TextEdit) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    if lines.is_empty() {
        return String::new();
    }
    let n = lines.len();
    match *e {
        TextEdit::DropLine { at } => {
            lines.remove(at % n);
        }
        TextEdit::RepeatLine { at } => {
            let line = lines[at % n].clone();
            lines.insert(at % n, line);
        }
        TextEdit::SwapLines { a, b } => lines.swap(a % n, b % n),
        TextEdit::Token { at, .. } | TextEdit::Scale { at, .. } => {
            // The at-th token of the file, by line.
            let counts: Vec<usize> = lines.iter().map(|l| l.split_whitespace().count()).collect();
            let total: usize = counts.iter().sum();
            if total > 0 {
                let mut k = at % total;
                let line = counts
                    .iter()
                    .position(|&c| {
                        let here = k < c;
                        if !here {
                            k -= c;
                        }
                        here
                    })
                    .expect("in range");
                let mut tokens: Vec<String> =
                    lines[line].split_whitespace().map(str::to_owned).collect();
                tokens[k] = match *e {
                    TextEdit::Token { with, .. } => HOSTILE_TOKENS[with].to_owned(),
                    TextEdit::Scale { factor, .. } => match tokens[k].parse::<i64>() {
                        Ok(i) => i.saturating_mul(factor).to_string(),
                        Err(_) => match tokens[k].parse::<f64>() {
                            Ok(x) => (x * factor as f64).to_string(),
                            Err(_) => tokens[k].clone(),
                        },
                    },
                    _ => unreachable!(),
                };
                lines[line] = tokens.join(" ");
            }
        }
    }
    lines.join("\n") + "\n"
}

/// One edit of a binary STL: its count, a coordinate, or its length.
#[derive(Clone, Debug)]
enum BinaryEdit {
    /// The header claims this many triangles.
    Count(u32),
    /// The header claims the true count plus this (wrapping).
    CountOff(i32),
    /// Coordinate `at` (over all corners) becomes `value`.
    Coordinate { at: usize, value: f32 },
    /// Keep this many bytes.
    Truncate(usize),
    /// Append this many bytes.
    Append(usize),
    /// Begin with "solid" (as many exporters write into the header).
    SolidHeader,
}

fn binary_edit() -> impl Strategy<Value = BinaryEdit> {
    let value = prop::sample::select(vec![
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        f32::MIN_POSITIVE,
        -0.0,
        0.0,
        1e-45,
        1.0,
    ]);
    prop_oneof![
        any::<u32>().prop_map(BinaryEdit::Count),
        (-3i32..=3).prop_map(BinaryEdit::CountOff),
        (any::<usize>(), value).prop_map(|(at, value)| BinaryEdit::Coordinate { at, value }),
        any::<usize>().prop_map(BinaryEdit::Truncate),
        (1usize..120).prop_map(BinaryEdit::Append),
        Just(BinaryEdit::SolidHeader),
    ]
}

fn apply_binary(bytes: &mut Vec<u8>, e: &BinaryEdit) {
    let count = bytes
        .get(80..84)
        .map_or(0, |c| u32::from_le_bytes(c.try_into().unwrap()));
    match *e {
        BinaryEdit::Count(c) if bytes.len() >= 84 => {
            bytes[80..84].copy_from_slice(&c.to_le_bytes())
        }
        BinaryEdit::CountOff(d) if bytes.len() >= 84 => {
            bytes[80..84].copy_from_slice(&count.wrapping_add_signed(d).to_le_bytes())
        }
        BinaryEdit::Coordinate { at, value } => {
            let triangles = bytes.len().saturating_sub(84) / 50;
            if triangles > 0 {
                let k = at % (triangles * 9);
                let offset = 84 + 50 * (k / 9) + 12 + 4 * (k % 9);
                bytes[offset..offset + 4].copy_from_slice(&value.to_le_bytes());
            }
        }
        BinaryEdit::Truncate(n) => bytes.truncate(n % (bytes.len() + 1)),
        BinaryEdit::Append(n) => bytes.extend(std::iter::repeat_n(0x20, n)),
        BinaryEdit::SolidHeader if bytes.len() >= 5 => bytes[..5].copy_from_slice(b"solid"),
        _ => {}
    }
}

/// Reads `bytes`; checks the allocation bound, the write-back of what is
/// read, and the solid built from it. The label says how far it got.
fn exercise(bytes: &[u8], format: Format) -> Result<String, TestCaseError> {
    let (read, heap) = alloc_meter::peak(|| read_bytes(bytes, format));
    prop_assert!(
        heap <= 64 * bytes.len() + (1 << 20),
        "{heap} bytes of heap to read {} bytes",
        bytes.len()
    );
    let soup = match read {
        Ok(soup) => soup,
        Err(e) => {
            check_read_error(&e, bytes)?;
            return Ok(format!("read error: {}", fuzz::variant(&e)));
        }
    };
    // What was read writes back to the same soup, bit for bit.
    for (f, text) in [
        (Format::Obj, soup.to_obj_string()),
        (Format::Off, soup.to_off_string()),
    ] {
        let back = read_bytes(text.as_bytes(), f);
        prop_assert!(
            matches!(&back, Ok(b) if *b == soup),
            "{f:?} write-back differs: {back:?}"
        );
    }
    let (built, heap) = alloc_meter::peak(|| Solid::from_soup(&soup));
    prop_assert!(
        heap <= 64 * bytes.len() + (1 << 20),
        "{heap} bytes to build"
    );
    match built {
        Ok(solid) => {
            let chi = solid.euler_characteristic();
            let shells = solid.shell_count() as i64;
            prop_assert!(
                chi % 2 == 0 && chi <= 2 * shells,
                "chi {chi}, {shells} shells"
            );
            prop_assert!(solid.volume() > 0.0 && solid.volume().is_finite());
            Ok("solid".into())
        }
        Err(e) => Ok(format!("build error: {}", fuzz::variant(&e))),
    }
}

/// A read error names a line that exists, or a triangle and byte offset
/// inside the file.
fn check_read_error(e: &ReadError, bytes: &[u8]) -> Result<(), TestCaseError> {
    let lines = bytes.split(|&b| b == b'\n').count().max(1);
    let text = e.to_string();
    if let Some(rest) = text.strip_prefix("line ") {
        let line: usize = rest.split(':').next().unwrap().parse().unwrap();
        prop_assert!(line >= 1 && line <= lines, "{text} ({lines} lines)");
    }
    if let ReadError::StlNonFinite { offset, .. } | ReadError::StlTruncated { offset, .. } = e {
        prop_assert!(*offset as usize <= bytes.len(), "{text}");
    }
    Ok(())
}

#[test]
fn text_files_with_format_aware_edits() {
    let files: Vec<(Format, String)> = files()
        .into_iter()
        .filter(|(f, b)| *f != Format::Stl || !stl::is_binary(b))
        .map(|(f, b)| (f, String::from_utf8(b).unwrap()))
        .collect();
    let tally = fuzz::fuzz_edits(
        "text_files_with_format_aware_edits",
        2000,
        &files,
        text_edit(),
        1..4,
        |(_, text), e| *text = apply_text(text, e),
        |(format, text)| exercise(text.as_bytes(), *format),
    );
    for label in [
        "solid",
        "read error: NonFiniteCoordinate",
        "build error: OpenSurface",
    ] {
        assert!(tally.contains_key(label), "no {label:?} in {tally:?}");
    }
}

#[test]
fn binary_stl_with_lying_headers() {
    let files: Vec<Vec<u8>> = files()
        .into_iter()
        .filter(|(f, b)| *f == Format::Stl && stl::is_binary(b))
        .map(|(_, b)| b)
        .collect();
    let tally = fuzz::fuzz_edits(
        "binary_stl_with_lying_headers",
        2000,
        &files,
        binary_edit(),
        1..4,
        apply_binary,
        |bytes| exercise(bytes, Format::Stl),
    );
    for label in [
        "solid",
        "read error: StlTruncated",
        "read error: StlNonFinite",
    ] {
        assert!(tally.contains_key(label), "no {label:?} in {tally:?}");
    }
}

/// Headers that declare far more than the file holds are refused by
/// counting, before anything is reserved: a 60-byte OFF file declaring 2^63
/// vertices, a binary STL header declaring 2^32 - 1 triangles.
#[test]
fn declared_counts_are_checked_before_reserving() {
    let cases: Vec<(Format, Vec<u8>)> = vec![
        (
            Format::Off,
            b"OFF\n9223372036854775807 1 0\n0 0 0\n".to_vec(),
        ),
        (
            Format::Off,
            b"OFF\n3 18446744073709551615 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".to_vec(),
        ),
        (
            Format::Off,
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n18446744073709551615 0 1 2\n".to_vec(),
        ),
        (Format::Stl, {
            let mut b = shapes::cube(1.0).to_stl_binary();
            b[80..84].copy_from_slice(&u32::MAX.to_le_bytes());
            b
        }),
        (Format::Obj, b"v 0 0 0\nf 1 2 4294967295\n".to_vec()),
    ];
    for (format, bytes) in cases {
        let (result, heap) = alloc_meter::peak(|| read_bytes(&bytes, format));
        assert!(
            result.is_err(),
            "{format:?} {:?}",
            String::from_utf8_lossy(&bytes)
        );
        assert!(heap < 64 * 1024, "{format:?}: {heap} bytes");
    }
}
