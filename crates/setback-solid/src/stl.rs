//! STL, ASCII and binary: reading triangles ([`read`]) and writing them
//! ([`PolygonSoup::to_stl_ascii`], [`PolygonSoup::to_stl_binary`]).
//!
//! STL stores each triangle with its own three corners. The reader welds
//! corners whose positions are bitwise equal (after turning `-0.0` into
//! `0.0`), never by distance, so the soup has shared vertices; merging the
//! triangles of one planar face is left to [`crate::Solid::from_soup`].
//! Stored facet normals are ignored: the corner order gives the orientation.
//!
//! Binary or ASCII is decided by content: a file whose length is exactly
//! `84 + 50 n`, with `n` the count at byte 80, is binary even if it begins
//! with `solid` (many exporters write that into the binary header); otherwise
//! a file beginning with `solid` and containing no NUL byte is ASCII, and
//! anything else is binary, whose size errors then say what is wrong.

use crate::polygon;
use crate::text::{self, excerpt, fmt_f64};
use crate::weld::Welder;
use crate::{Format, PolygonSoup, ReadError, SourceMap};
use glam::DVec3;
use std::fmt::Write;

/// Bytes before the first triangle of a binary STL: header and count.
const HEADER_LEN: u64 = 84;
/// Bytes per triangle of a binary STL: normal, three corners, attribute.
const TRIANGLE_LEN: u64 = 50;

/// Reads STL file contents, ASCII or binary.
///
/// ```
/// use setback_solid::shapes;
/// let cube = shapes::cube(1.0);
/// let soup = setback_solid::stl::read(&cube.to_stl_binary()).unwrap();
/// assert_eq!((soup.vertices.len(), soup.polygons.len()), (8, 12));
/// ```
pub fn read(bytes: &[u8]) -> Result<PolygonSoup, ReadError> {
    read_mapped(bytes).map(|(soup, _)| soup)
}

/// Reads STL file contents, with (for ASCII STL) the line of every facet's
/// `facet` keyword and of every distinct corner's first `vertex`.
pub fn read_mapped(bytes: &[u8]) -> Result<(PolygonSoup, SourceMap), ReadError> {
    if is_binary(bytes) {
        read_binary(bytes).map(|soup| (soup, SourceMap::without_lines(Format::Stl)))
    } else if text::is_blank(bytes) {
        Err(ReadError::Empty)
    } else {
        read_ascii(bytes)
    }
}

/// Whether `bytes` are to be read as binary STL (see the module docs).
pub fn is_binary(bytes: &[u8]) -> bool {
    if let Some(count) = declared_count(bytes) {
        if HEADER_LEN + TRIANGLE_LEN * count == bytes.len() as u64 {
            return true;
        }
    }
    let text = bytes.strip_prefix(text::BOM).unwrap_or(bytes);
    let start = text
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(text.len());
    let solid = text[start..]
        .get(..5)
        .is_some_and(|w| w.eq_ignore_ascii_case(b"solid"));
    let blank = start == text.len();
    !(blank || solid && !text.contains(&0))
}

/// The triangle count at byte 80 of a binary STL.
fn declared_count(bytes: &[u8]) -> Option<u64> {
    let count: [u8; 4] = bytes.get(80..84)?.try_into().ok()?;
    Some(u32::from_le_bytes(count) as u64)
}

fn read_binary(bytes: &[u8]) -> Result<PolygonSoup, ReadError> {
    let len = bytes.len() as u64;
    let declared = declared_count(bytes).ok_or(ReadError::StlTooShort { len: bytes.len() })?;
    let expected_len = HEADER_LEN + TRIANGLE_LEN * declared;
    if len < expected_len {
        let first_incomplete = (len - HEADER_LEN) / TRIANGLE_LEN;
        return Err(ReadError::StlTruncated {
            declared,
            expected_len,
            len,
            first_incomplete,
            offset: HEADER_LEN + TRIANGLE_LEN * first_incomplete,
        });
    }
    if len > expected_len {
        return Err(ReadError::StlTrailingBytes {
            declared,
            expected_len,
            len,
        });
    }
    if declared == 0 {
        return Err(ReadError::NoPolygons);
    }
    // `declared` is now bounded by the file's length.
    let mut welder = Welder::default();
    let mut polygons = Vec::with_capacity(declared as usize);
    for (triangle, record) in bytes[HEADER_LEN as usize..]
        .chunks_exact(TRIANGLE_LEN as usize)
        .enumerate()
    {
        let record_offset = HEADER_LEN + TRIANGLE_LEN * triangle as u64;
        let mut corners = [0u32; 3];
        for (k, corner) in corners.iter_mut().enumerate() {
            let mut xyz = [0.0f64; 3];
            for (c, value) in xyz.iter_mut().enumerate() {
                // Corners start after the 12-byte normal.
                let at = 12 + 12 * k + 4 * c;
                let v = f32::from_le_bytes([
                    record[at],
                    record[at + 1],
                    record[at + 2],
                    record[at + 3],
                ]);
                if !v.is_finite() {
                    return Err(ReadError::StlNonFinite {
                        triangle: triangle as u64,
                        offset: record_offset + at as u64,
                        value: v,
                    });
                }
                *value = v as f64;
            }
            *corner = welder.insert(DVec3::from_array(xyz));
        }
        polygons.push(corners.to_vec());
    }
    Ok(PolygonSoup {
        vertices: welder.vertices,
        polygons,
    })
}

/// Where the ASCII reader is in the `solid / facet / outer loop / vertex` nesting.
#[derive(Clone, Copy, PartialEq)]
enum State {
    /// Before `solid`, or after `endsolid`.
    Outside,
    /// Between facets.
    InSolid,
    /// After `facet normal ...`.
    InFacet,
    /// After `outer loop`, with this many corners read.
    InLoop(usize),
    /// After `endloop`.
    AfterLoop,
}

fn read_ascii(bytes: &[u8]) -> Result<(PolygonSoup, SourceMap), ReadError> {
    let mut welder = Welder::default();
    let mut polygons = Vec::new();
    let mut map = SourceMap::without_lines(Format::Stl);
    let mut facet_line = 0;
    let mut corners = [0u32; 3];
    let mut state = State::Outside;
    let mut last_line = 1;
    for (line, text) in text::lines(bytes) {
        last_line = line;
        let mut tokens = text.split_ascii_whitespace();
        let Some(keyword) = tokens.next() else {
            continue;
        };
        let is = |k: &str| keyword.eq_ignore_ascii_case(k);
        let unexpected = |expected| ReadError::UnexpectedToken {
            line,
            expected,
            found: excerpt(keyword),
        };
        state = match state {
            State::Outside if is("solid") => State::InSolid,
            State::Outside => return Err(unexpected("\"solid\"")),
            State::InSolid if is("facet") => {
                facet_line = line;
                State::InFacet // the normal is not used
            }
            State::InSolid if is("endsolid") => State::Outside,
            State::InSolid => return Err(unexpected("\"facet\" or \"endsolid\"")),
            State::InFacet if is("outer") => match tokens.next() {
                Some(t) if t.eq_ignore_ascii_case("loop") => State::InLoop(0),
                _ => {
                    return Err(ReadError::Missing {
                        line,
                        what: "\"loop\" after \"outer\"",
                    })
                }
            },
            State::InFacet => return Err(unexpected("\"outer loop\"")),
            State::InLoop(n) if n < 3 && is("vertex") => {
                corners[n] = welder.insert(text::point(&mut tokens, line)?);
                if corners[n] as usize == map.vertex_lines.len() {
                    map.vertex_lines.push(line);
                }
                State::InLoop(n + 1)
            }
            State::InLoop(3) if is("endloop") => {
                polygons.push(corners.to_vec());
                map.polygon_lines.push(facet_line);
                State::AfterLoop
            }
            State::InLoop(n) if is("endloop") => {
                return Err(ReadError::TooFewVertices { line, count: n })
            }
            State::InLoop(n) if n < 3 => return Err(unexpected("\"vertex\"")),
            State::InLoop(_) => return Err(unexpected("\"endloop\" (a facet has 3 vertices)")),
            State::AfterLoop if is("endfacet") => State::InSolid,
            State::AfterLoop => return Err(unexpected("\"endfacet\"")),
        };
    }
    let missing = match state {
        State::Outside => None,
        State::InSolid => Some("\"endsolid\""),
        State::InFacet => Some("\"outer loop\""),
        State::InLoop(_) => Some("\"endloop\""),
        State::AfterLoop => Some("\"endfacet\""),
    };
    if let Some(what) = missing {
        return Err(ReadError::Missing {
            line: last_line,
            what,
        });
    }
    if polygons.is_empty() {
        return Err(ReadError::NoPolygons);
    }
    let soup = PolygonSoup {
        vertices: welder.vertices,
        polygons,
    };
    Ok((soup, map))
}

impl PolygonSoup {
    /// Each polygon split into triangles (ear clipping, so non-convex
    /// polygons work too), with the triangle's unit normal.
    fn stl_triangles(&self) -> impl Iterator<Item = (DVec3, [DVec3; 3])> + '_ {
        self.polygons.iter().flat_map(move |p| {
            let points: Vec<DVec3> = p.iter().map(|&i| self.vertices[i as usize]).collect();
            polygon::triangulate(&points)
                .into_iter()
                .map(move |[a, b, c]| {
                    let t = [points[a], points[b], points[c]];
                    ((t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero(), t)
                })
                .collect::<Vec<_>>()
        })
    }

    /// The soup as ASCII STL; coordinates read back bit for bit.
    pub fn to_stl_ascii(&self) -> String {
        let mut s = String::from("solid setback\n");
        for (n, t) in self.stl_triangles() {
            let _ = writeln!(
                s,
                "  facet normal {} {} {}",
                fmt_f64(n.x),
                fmt_f64(n.y),
                fmt_f64(n.z)
            );
            s.push_str("    outer loop\n");
            for v in t {
                let _ = writeln!(
                    s,
                    "      vertex {} {} {}",
                    fmt_f64(v.x),
                    fmt_f64(v.y),
                    fmt_f64(v.z)
                );
            }
            s.push_str("    endloop\n  endfacet\n");
        }
        s.push_str("endsolid setback\n");
        s
    }

    /// The soup as binary STL. Coordinates are rounded to 32-bit floats, as
    /// the format demands.
    pub fn to_stl_binary(&self) -> Vec<u8> {
        let triangles: Vec<_> = self.stl_triangles().collect();
        let mut out = Vec::with_capacity(84 + 50 * triangles.len());
        let mut header = [b' '; 80];
        header[..21].copy_from_slice(b"binary, setback-solid");
        out.extend_from_slice(&header);
        out.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
        for (n, t) in triangles {
            for v in [n, t[0], t[1], t[2]] {
                for c in v.to_array() {
                    out.extend_from_slice(&(c as f32).to_le_bytes());
                }
            }
            out.extend_from_slice(&[0, 0]);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    /// An input and a check of the error it must give.
    type Case = (String, fn(&ReadError) -> bool);

    use super::*;
    use crate::shapes;

    const TRIANGLE: &str = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";

    #[test]
    fn round_trips_weld_shared_corners() {
        let cube = shapes::cube(1.0);
        for bytes in [cube.to_stl_ascii().into_bytes(), cube.to_stl_binary()] {
            let soup = read(&bytes).unwrap();
            assert_eq!(soup.vertices.len(), 8);
            assert_eq!(soup.polygons.len(), 12);
        }
    }

    #[test]
    fn non_convex_polygons_are_triangulated_correctly() {
        let bracket = shapes::l_bracket(3.0, 2.0, 0.5, 1.0);
        let soup = read(bracket.to_stl_ascii().as_bytes()).unwrap();
        assert_eq!(soup.vertices.len(), 12);
        assert_eq!(soup.polygons.len(), bracket.triangle_count());
        let solid = crate::Solid::from_soup(&soup).unwrap();
        assert_eq!(solid.faces().len(), 8);
    }

    #[test]
    fn ascii_coordinates_are_exact() {
        let soup = shapes::regular_pyramid(5, 1.0, 0.3);
        let back = read(soup.to_stl_ascii().as_bytes()).unwrap();
        let mut a: Vec<_> = soup
            .vertices
            .iter()
            .map(|v| v.to_array().map(f64::to_bits))
            .collect();
        let mut b: Vec<_> = back
            .vertices
            .iter()
            .map(|v| v.to_array().map(f64::to_bits))
            .collect();
        a.sort();
        b.sort();
        assert_eq!(a, b);
    }

    #[test]
    fn binary_beginning_with_solid_is_detected_by_size() {
        let mut bytes = shapes::cube(1.0).to_stl_binary();
        bytes[..5].copy_from_slice(b"solid");
        assert!(is_binary(&bytes));
        assert_eq!(read(&bytes).unwrap().polygons.len(), 12);
    }

    #[test]
    fn negative_zero_welds_with_zero() {
        let text = TRIANGLE.replace("vertex 0 1 0", "vertex -0 1 0").replace("endsolid t\n", "")
            + "facet normal 0 0 1\nouter loop\nvertex 0 1 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid\n";
        let soup = read(text.as_bytes()).unwrap();
        assert_eq!(soup.vertices.len(), 4);
    }

    #[test]
    fn byte_order_mark() {
        let text = format!("\u{feff}{TRIANGLE}");
        assert_eq!(read(text.as_bytes()).unwrap().polygons.len(), 1);
        let obj = format!("\u{feff}{}", crate::shapes::cube(1.0).to_obj_string());
        assert_eq!(crate::obj::read(obj.as_bytes()).unwrap().polygons.len(), 6);
    }

    #[test]
    fn several_solids_and_any_case() {
        let text = format!("{TRIANGLE}{}", TRIANGLE.to_uppercase());
        assert_eq!(read(text.as_bytes()).unwrap().polygons.len(), 2);
    }

    #[test]
    fn binary_hostile_inputs() {
        let good = shapes::cube(1.0).to_stl_binary();
        let mut huge = good[..84 + 100].to_vec();
        huge[80..84].copy_from_slice(&1_000_000_000u32.to_le_bytes());
        let e = read(&huge).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::StlTruncated {
                    declared: 1_000_000_000,
                    len: 184,
                    first_incomplete: 2,
                    offset: 184,
                    ..
                }
            ),
            "{e:?}"
        );

        let e = read(&good[..good.len() - 7]).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::StlTruncated {
                    first_incomplete: 11,
                    offset: 634,
                    ..
                }
            ),
            "{e:?}"
        );

        let mut long = good.clone();
        long.push(0);
        assert!(matches!(
            read(&long).unwrap_err(),
            ReadError::StlTrailingBytes { .. }
        ));

        assert!(matches!(
            read(b"hello").unwrap_err(),
            ReadError::StlTooShort { len: 5 }
        ));
        assert!(matches!(read(b"").unwrap_err(), ReadError::Empty));
        assert!(matches!(read(b"  \n").unwrap_err(), ReadError::Empty));

        let mut zero = good[..84].to_vec();
        zero[80..84].copy_from_slice(&0u32.to_le_bytes());
        assert!(matches!(read(&zero).unwrap_err(), ReadError::NoPolygons));

        let mut nan = good.clone();
        let at = 84 + 50 * 3 + 12 + 4; // triangle 3, first corner, y
        nan[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        let e = read(&nan).unwrap_err();
        assert!(
            matches!(
                e,
                ReadError::StlNonFinite {
                    triangle: 3,
                    offset: 250,
                    ..
                }
            ),
            "{e:?}"
        );
        let mut inf = good;
        inf[84 + 12..84 + 16].copy_from_slice(&f32::INFINITY.to_le_bytes());
        assert!(matches!(
            read(&inf).unwrap_err(),
            ReadError::StlNonFinite {
                triangle: 0,
                offset: 96,
                ..
            }
        ));
    }

    #[test]
    fn ascii_hostile_inputs() {
        let cases: Vec<Case> = vec![
            ("solid t\nendsolid t\n".into(), |e| {
                matches!(e, ReadError::NoPolygons)
            }),
            (TRIANGLE.replace("endsolid t\n", ""), |e| {
                matches!(
                    e,
                    ReadError::Missing {
                        line: 9,
                        what: "\"endsolid\""
                    }
                )
            }),
            (TRIANGLE.replace("vertex 1 0 0", "vertex 1 0 nan"), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 5, .. })
            }),
            (TRIANGLE.replace("vertex 1 0 0", "vertex 1e400 0 0"), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 5, .. })
            }),
            (TRIANGLE.replace("vertex 1 0 0", "vertex 1 0"), |e| {
                matches!(
                    e,
                    ReadError::Missing {
                        line: 5,
                        what: "z coordinate"
                    }
                )
            }),
            (TRIANGLE.replace("vertex 1 0 0", "vertex 1 O 0"), |e| {
                matches!(e, ReadError::InvalidNumber { line: 5, .. })
            }),
            (TRIANGLE.replace("vertex 0 1 0\n", ""), |e| {
                matches!(e, ReadError::TooFewVertices { line: 6, count: 2 })
            }),
            (
                TRIANGLE.replace("vertex 0 1 0\n", "vertex 0 1 0\nvertex 1 1 0\n"),
                |e| matches!(e, ReadError::UnexpectedToken { line: 7, .. }),
            ),
            (TRIANGLE.replace("endfacet\n", ""), |e| {
                matches!(e, ReadError::UnexpectedToken { line: 8, .. })
            }),
            (TRIANGLE.replace("outer loop", "outer"), |e| {
                matches!(e, ReadError::Missing { line: 3, .. })
            }),
            (TRIANGLE[..38].to_owned(), |e| {
                matches!(e, ReadError::Missing { .. })
            }),
            ("solid t\nfoo\n".into(), |e| {
                matches!(e, ReadError::UnexpectedToken { line: 2, .. })
            }),
        ];
        for (text, expected) in cases {
            let e = read(text.as_bytes()).unwrap_err();
            assert!(expected(&e), "{text:?} gave {e:?}");
        }
    }
}
