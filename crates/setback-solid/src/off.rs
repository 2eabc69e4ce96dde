//! OFF (Object File Format): reading polygons ([`read`]) and writing them
//! ([`PolygonSoup::to_off_string`]).
//!
//! Read: an optional header keyword (`OFF`, or `COFF`, `NOFF`, `CNOFF`,
//! `STOFF`... whose extra per-vertex values are ignored), the counts
//! `vertices faces [edges]` (on the header's line or the next), one vertex
//! per line (`x y z`, further values ignored), then one face per line
//! (`n i1 ... in`, 0-based indices, colour values after them ignored).
//! `#` starts a comment; blank lines are skipped. 4D, n-dimensional and
//! binary OFF are refused with [`ReadError::UnsupportedVariant`].

use crate::text::{self, excerpt, fmt_f64};
use crate::{Format, PolygonSoup, ReadError, SourceMap};
use std::borrow::Cow;
use std::fmt::Write;

/// Reads OFF file contents.
///
/// ```
/// let soup = setback_solid::off::read(b"OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n").unwrap();
/// assert_eq!(soup.polygons, vec![vec![0, 1, 2]]);
/// ```
pub fn read(bytes: &[u8]) -> Result<PolygonSoup, ReadError> {
    read_mapped(bytes).map(|(soup, _)| soup)
}

/// Reads OFF file contents, with the line of every vertex and face.
pub fn read_mapped(bytes: &[u8]) -> Result<(PolygonSoup, SourceMap), ReadError> {
    if text::is_blank(bytes) {
        return Err(ReadError::Empty);
    }
    // Non-empty lines without comments: bounded by the input's size.
    let lines: Vec<(usize, Cow<str>)> = text::lines(bytes)
        .map(|(n, line)| match line.find('#') {
            Some(cut) => (n, Cow::Owned(line[..cut].to_owned())),
            None => (n, line),
        })
        .filter(|(_, line)| !line.trim().is_empty())
        .collect();
    let Some((header_line, header)) = lines.first() else {
        return Err(ReadError::Empty); // only comments
    };
    let header_line = *header_line;
    let mut rest = &lines[1..];

    // Header keyword, then the counts on the same line or the next.
    let mut tokens: Vec<&str> = header.split_ascii_whitespace().collect();
    let first = tokens[0];
    if first.parse::<u64>().is_err() {
        // `OFF8 6 12`: the vertex count glued to the keyword, as other
        // readers accept.
        let (keyword, glued) = split_glued_count(first);
        check_header(keyword, tokens.get(1).copied(), header_line)?;
        tokens.remove(0);
        if let Some(count) = glued {
            tokens.insert(0, count);
        }
    }
    let mut counts_line = header_line;
    if tokens.is_empty() {
        let Some((n, line)) = rest.first() else {
            return Err(ReadError::Missing {
                line: header_line,
                what: "vertex and face counts",
            });
        };
        counts_line = *n;
        tokens = line.split_ascii_whitespace().collect();
        rest = &rest[1..];
    }
    let vertex_count = count(tokens.first(), counts_line, "vertex count")?;
    let face_count = count(tokens.get(1), counts_line, "face count")?;

    // Every vertex and face takes a line: refuse counts the file cannot hold
    // before reserving anything for them.
    if vertex_count > rest.len() as u64 {
        return Err(ReadError::CountExceedsFile {
            line: counts_line,
            what: "vertices",
            declared: vertex_count,
            available: rest.len(),
        });
    }
    let (vertex_lines, rest) = rest.split_at(vertex_count as usize);
    if face_count > rest.len() as u64 {
        return Err(ReadError::CountExceedsFile {
            line: counts_line,
            what: "faces",
            declared: face_count,
            available: rest.len(),
        });
    }
    if vertex_count > u32::MAX as u64 {
        return Err(ReadError::TooManyVertices { line: counts_line });
    }

    let mut soup = PolygonSoup::new();
    soup.vertices.reserve(vertex_lines.len());
    for (n, line) in vertex_lines {
        soup.vertices
            .push(text::point(&mut line.split_ascii_whitespace(), *n)?);
    }
    for (n, line) in &rest[..face_count as usize] {
        soup.polygons.push(face(line, *n, soup.vertices.len())?);
    }
    if soup.polygons.is_empty() {
        return Err(ReadError::NoPolygons);
    }
    let map = SourceMap {
        format: Format::Off,
        vertex_lines: vertex_lines.iter().map(|(n, _)| *n).collect(),
        polygon_lines: rest[..face_count as usize]
            .iter()
            .map(|(n, _)| *n)
            .collect(),
    };
    Ok((soup, map))
}

/// `("OFF", Some("8"))` for `OFF8`; the token alone if no digits follow
/// the keyword.
fn split_glued_count(token: &str) -> (&str, Option<&str>) {
    let end = token
        .find("OFF")
        .or_else(|| token.find("off"))
        .map(|i| i + 3);
    match end {
        Some(end) if end < token.len() && token[end..].bytes().all(|b| b.is_ascii_digit()) => {
            (&token[..end], Some(&token[end..]))
        }
        _ => (token, None),
    }
}

/// Accepts `[ST][C][N]OFF` (`off` also), refuses the 4D, n-dimensional and
/// binary variants (`[ST][C][N][4][n]OFF`, `OFF BINARY`), and reports
/// anything else as a missing header.
fn check_header(keyword: &str, next: Option<&str>, line: usize) -> Result<(), ReadError> {
    let missing = || ReadError::MissingHeader {
        line,
        found: excerpt(keyword),
    };
    let prefix = keyword
        .strip_suffix("OFF")
        .or_else(|| keyword.strip_suffix("off"))
        .ok_or_else(missing)?;
    let prefix = prefix.strip_prefix("ST").unwrap_or(prefix);
    let prefix = prefix.strip_prefix('C').unwrap_or(prefix);
    let prefix = prefix.strip_prefix('N').unwrap_or(prefix);
    let binary = next.is_some_and(|t| t.eq_ignore_ascii_case("BINARY"));
    if binary || matches!(prefix, "4" | "n" | "4n") {
        let header = match next {
            Some(t) if binary => format!("{keyword} {t}"),
            _ => keyword.to_owned(),
        };
        return Err(ReadError::UnsupportedVariant { line, header });
    }
    if !prefix.is_empty() {
        return Err(missing());
    }
    Ok(())
}

fn count(token: Option<&&str>, line: usize, what: &'static str) -> Result<u64, ReadError> {
    let token = token.ok_or(ReadError::Missing { line, what })?;
    token.parse().map_err(|_| ReadError::InvalidCount {
        line,
        token: excerpt(token),
    })
}

/// One face line: `n i1 ... in [colour...]`.
fn face(line_text: &str, line: usize, vertex_count: usize) -> Result<Vec<u32>, ReadError> {
    let mut tokens = line_text.split_ascii_whitespace();
    let n = count(tokens.next().as_ref(), line, "face vertex count")?;
    if n < 3 {
        return Err(ReadError::TooFewVertices {
            line,
            count: n as usize,
        });
    }
    let mut polygon = Vec::new(); // not `with_capacity(n)`: n is unchecked
    for _ in 0..n {
        let token = tokens.next().ok_or(ReadError::Missing {
            line,
            what: "vertex index",
        })?;
        let index: i64 = token.parse().map_err(|_| ReadError::InvalidIndex {
            line,
            token: excerpt(token),
        })?;
        if index < 0 || index as u64 >= vertex_count as u64 {
            return Err(ReadError::IndexOutOfRange {
                line,
                index,
                vertex_count,
            });
        }
        polygon.push(index as u32);
    }
    Ok(polygon)
}

impl PolygonSoup {
    /// The soup as OFF text. Coordinates are written so that they read back
    /// bit for bit.
    pub fn to_off_string(&self) -> String {
        let mut s = String::from("OFF\n# written by setback-solid\n");
        let _ = writeln!(s, "{} {} 0", self.vertices.len(), self.polygons.len());
        for v in &self.vertices {
            let _ = writeln!(s, "{} {} {}", fmt_f64(v.x), fmt_f64(v.y), fmt_f64(v.z));
        }
        for p in &self.polygons {
            let _ = write!(s, "{}", p.len());
            for i in p {
                let _ = write!(s, " {i}");
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    /// An input and a check of the error it must give.
    type Case = (String, fn(&ReadError) -> bool);

    use super::*;
    use glam::DVec3;

    fn read_str(s: &str) -> Result<PolygonSoup, ReadError> {
        read(s.as_bytes())
    }

    #[test]
    fn round_trip() {
        for soup in [
            crate::shapes::cube(2.5),
            crate::shapes::regular_pyramid(5, 1.0, 1e-7),
            crate::shapes::menger_sponge(1),
        ] {
            assert_eq!(read_str(&soup.to_off_string()).unwrap(), soup);
        }
    }

    #[test]
    fn header_forms_comments_and_colours() {
        let body = "0 0 0\n1 0 0\n0 1 0 # comment\n\n3 0 1 2 0.5 0.5 0.5 1\n";
        for head in [
            "OFF\n3 1 0\n",
            "OFF 3 1 0\n",
            "OFF3 1 0\n",
            "# c\nOFF\n# c\n3 1\n",
            "3 1 0\n",
            "COFF\n3 1 0\n",
            "off 3 1 3\n",
        ] {
            let soup = read_str(&format!("{head}{body}")).unwrap();
            assert_eq!(soup.vertices[2], DVec3::Y, "{head:?}");
            assert_eq!(soup.polygons, vec![vec![0, 1, 2]], "{head:?}");
        }
    }

    #[test]
    fn hostile_inputs() {
        let cases: Vec<Case> = vec![
            (String::new(), |e| matches!(e, ReadError::Empty)),
            ("# only a comment\n".into(), |e| {
                matches!(e, ReadError::Empty)
            }),
            ("OFF\n".into(), |e| {
                matches!(e, ReadError::Missing { line: 1, .. })
            }),
            ("OFF\n3\n".into(), |e| {
                matches!(
                    e,
                    ReadError::Missing {
                        line: 2,
                        what: "face count"
                    }
                )
            }),
            ("OFF\n3 -1 0\n".into(), |e| {
                matches!(e, ReadError::InvalidCount { line: 2, .. })
            }),
            ("PLY\n3 1 0\n".into(), |e| {
                matches!(e, ReadError::MissingHeader { line: 1, .. })
            }),
            ("4OFF\n3 1 0\n".into(), |e| {
                matches!(e, ReadError::UnsupportedVariant { line: 1, .. })
            }),
            ("nOFF\n3\n3 1 0\n".into(), |e| {
                matches!(e, ReadError::UnsupportedVariant { .. })
            }),
            ("OFF BINARY\n".into(), |e| {
                matches!(e, ReadError::UnsupportedVariant { .. })
            }),
            ("OFF\n1000000000 1 0\n0 0 0\n".into(), |e| {
                matches!(
                    e,
                    ReadError::CountExceedsFile {
                        line: 2,
                        what: "vertices",
                        declared: 1000000000,
                        available: 1
                    }
                )
            }),
            (
                "OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n".into(),
                |e| {
                    matches!(
                        e,
                        ReadError::CountExceedsFile {
                            what: "faces",
                            available: 1,
                            ..
                        }
                    )
                },
            ),
            ("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n".into(), |e| {
                matches!(e, ReadError::NoPolygons)
            }),
            ("OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n".into(), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 4, .. })
            }),
            (
                "OFF\n3 1 0\n0 0 0\n1 0 1e400\n0 1 0\n3 0 1 2\n".into(),
                |e| matches!(e, ReadError::NonFiniteCoordinate { line: 4, .. }),
            ),
            ("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n".into(), |e| {
                matches!(
                    e,
                    ReadError::Missing {
                        line: 4,
                        what: "z coordinate"
                    }
                )
            }),
            ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n".into(), |e| {
                matches!(
                    e,
                    ReadError::IndexOutOfRange {
                        line: 6,
                        index: 3,
                        vertex_count: 3
                    }
                )
            }),
            ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n".into(), |e| {
                matches!(
                    e,
                    ReadError::IndexOutOfRange {
                        line: 6,
                        index: -1,
                        ..
                    }
                )
            }),
            ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n".into(), |e| {
                matches!(e, ReadError::InvalidIndex { line: 6, .. })
            }),
            ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n".into(), |e| {
                matches!(e, ReadError::TooFewVertices { line: 6, count: 2 })
            }),
            (
                "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n".into(),
                |e| {
                    matches!(
                        e,
                        ReadError::Missing {
                            line: 6,
                            what: "vertex index"
                        }
                    )
                },
            ),
        ];
        for (text, expected) in cases {
            let e = read_str(&text).unwrap_err();
            assert!(expected(&e), "{text:?} gave {e:?}");
        }
    }
}
