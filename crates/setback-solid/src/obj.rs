//! Wavefront OBJ: reading polygons ([`read`]) and writing them
//! ([`PolygonSoup::to_obj_string`]).
//!
//! Read: `v x y z [w]` (further numbers, such as vertex colours, are checked
//! and ignored) and `f` with vertex references `i`, `i/t`, `i//n` or `i/t/n`;
//! positive indices count from 1 (and may refer to vertices defined later),
//! negative ones count back from the last vertex defined so far. A `\` at the
//! end of a line continues the statement on the next line; `#` starts a
//! comment. Every other statement (`vn`, `vt`, `g`, `o`, `s`, `usemtl`,
//! `mtllib`, `l`, `p`, free-form geometry...) is ignored.

use crate::text::{self, excerpt, fmt_f64};
use crate::{Format, PolygonSoup, ReadError, SourceMap};
use std::fmt::Write;

/// Reads OBJ file contents.
///
/// ```
/// let soup = setback_solid::obj::read(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3/1 -2/2 -1/3\n").unwrap();
/// assert_eq!(soup.polygons, vec![vec![0, 1, 2]]);
/// ```
pub fn read(bytes: &[u8]) -> Result<PolygonSoup, ReadError> {
    read_mapped(bytes).map(|(soup, _)| soup)
}

/// Reads OBJ file contents, with the line of every vertex and face (a
/// statement continued with `\\` is on its first line).
pub fn read_mapped(bytes: &[u8]) -> Result<(PolygonSoup, SourceMap), ReadError> {
    if text::is_blank(bytes) {
        return Err(ReadError::Empty);
    }
    let mut reader = Reader::default();
    // A statement continued with `\` is gathered here; errors name its first line.
    let mut continued: Option<(usize, String)> = None;
    for (number, line) in text::lines(bytes) {
        let line = line.trim_end();
        if let Some(head) = line.strip_suffix('\\') {
            let (_, joined) = continued.get_or_insert_with(|| (number, String::new()));
            joined.push_str(head);
            joined.push(' ');
            continue;
        }
        match continued.take() {
            Some((first, mut joined)) => {
                joined.push_str(line);
                reader.statement(first, &joined)?;
            }
            None => reader.statement(number, line)?,
        }
    }
    if let Some((first, joined)) = continued {
        reader.statement(first, &joined)?;
    }
    reader.finish()
}

#[derive(Default)]
struct Reader {
    soup: PolygonSoup,
    vertex_lines: Vec<usize>,
    polygon_lines: Vec<usize>,
    /// Positive indices beyond the vertices defined so far: (line, index as written).
    forward: Vec<(usize, i64)>,
}

impl Reader {
    fn statement(&mut self, line: usize, statement: &str) -> Result<(), ReadError> {
        let statement = statement.split('#').next().unwrap_or("");
        let mut tokens = statement.split_ascii_whitespace();
        match tokens.next() {
            Some("v") => self.vertex(line, tokens),
            Some("f") | Some("fo") => self.face(line, tokens),
            _ => Ok(()),
        }
    }

    fn vertex<'a>(
        &mut self,
        line: usize,
        mut tokens: impl Iterator<Item = &'a str>,
    ) -> Result<(), ReadError> {
        let p = text::point(&mut tokens, line)?;
        // w, or r g b colours: must be numbers, are not used.
        for t in tokens {
            text::number(t, line)?;
        }
        if self.soup.vertices.len() >= u32::MAX as usize {
            return Err(ReadError::TooManyVertices { line });
        }
        self.soup.vertices.push(p);
        self.vertex_lines.push(line);
        Ok(())
    }

    fn face<'a>(
        &mut self,
        line: usize,
        tokens: impl Iterator<Item = &'a str>,
    ) -> Result<(), ReadError> {
        let defined = self.soup.vertices.len();
        let mut polygon = Vec::new();
        for token in tokens {
            let index = vertex_reference(token, line)?;
            let resolved = match index {
                0 => return Err(ReadError::ZeroIndex { line }),
                i if i < 0 => {
                    let r = defined as i64 + i;
                    if r < 0 {
                        return Err(ReadError::IndexOutOfRange {
                            line,
                            index: i,
                            vertex_count: defined,
                        });
                    }
                    r
                }
                i => {
                    if i > u32::MAX as i64 {
                        return Err(ReadError::IndexOutOfRange {
                            line,
                            index: i,
                            vertex_count: defined,
                        });
                    }
                    if i as usize > defined {
                        self.forward.push((line, i));
                    }
                    i - 1
                }
            };
            polygon.push(resolved as u32);
        }
        if polygon.len() < 3 {
            return Err(ReadError::TooFewVertices {
                line,
                count: polygon.len(),
            });
        }
        self.soup.polygons.push(polygon);
        self.polygon_lines.push(line);
        Ok(())
    }

    fn finish(self) -> Result<(PolygonSoup, SourceMap), ReadError> {
        let count = self.soup.vertices.len();
        if let Some(&(line, index)) = self.forward.iter().find(|(_, i)| *i as usize > count) {
            return Err(ReadError::IndexOutOfRange {
                line,
                index,
                vertex_count: count,
            });
        }
        if self.soup.polygons.is_empty() {
            return Err(ReadError::NoPolygons);
        }
        let map = SourceMap {
            format: Format::Obj,
            vertex_lines: self.vertex_lines,
            polygon_lines: self.polygon_lines,
        };
        Ok((self.soup, map))
    }
}

/// The vertex index of a face token `i`, `i/t`, `i//n` or `i/t/n`, checking
/// that the texture and normal parts are empty or integers.
fn vertex_reference(token: &str, line: usize) -> Result<i64, ReadError> {
    let invalid = || ReadError::InvalidIndex {
        line,
        token: excerpt(token),
    };
    let mut parts = token.split('/');
    let vertex = parts
        .next()
        .unwrap_or("")
        .parse::<i64>()
        .map_err(|_| invalid())?;
    let mut others = 0;
    for part in parts {
        others += 1;
        if others > 2 || !(part.is_empty() || part.parse::<i64>().is_ok()) {
            return Err(invalid());
        }
    }
    Ok(vertex)
}

impl PolygonSoup {
    /// The soup as OBJ text: `v` lines, then one `f` line per polygon.
    /// Coordinates are written so that they read back bit for bit.
    pub fn to_obj_string(&self) -> String {
        let mut s = String::from("# written by setback-solid\n");
        for v in &self.vertices {
            let _ = writeln!(s, "v {} {} {}", fmt_f64(v.x), fmt_f64(v.y), fmt_f64(v.z));
        }
        for p in &self.polygons {
            s.push('f');
            for i in p {
                let _ = write!(s, " {}", i + 1);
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

    const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

    fn read_str(s: &str) -> Result<PolygonSoup, ReadError> {
        read(s.as_bytes())
    }

    #[test]
    fn round_trip() {
        for soup in [
            crate::shapes::cube(1.0),
            crate::shapes::regular_pyramid(7, 1.3, 0.1),
            crate::shapes::l_bracket(3.0, 2.0, 0.5, 1.0),
        ] {
            assert_eq!(read_str(&soup.to_obj_string()).unwrap(), soup);
        }
    }

    #[test]
    fn all_reference_forms_and_ignored_statements() {
        let text = "# comment\nmtllib a.mtl\no thing\ng group\ns off\nusemtl red\n\
                    v 0 0 0 1\nv 1 0 0\r\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\n\
                    vt 0 0\nvn 0 0 1\n\
                    f 1/1/1 2//1 3/1 4 # quad\n\
                    f -4 -3 \\\n -2\n";
        let soup = read_str(text).unwrap();
        assert_eq!(soup.vertices[2], DVec3::new(1.0, 1.0, 0.0));
        assert_eq!(soup.polygons, vec![vec![0, 1, 2, 3], vec![0, 1, 2]]);
    }

    #[test]
    fn forward_references_are_allowed() {
        let soup = read_str("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap();
        assert_eq!(soup.polygons.len(), 1);
    }

    #[test]
    fn large_polygon() {
        let mut text = String::new();
        for i in 0..100 {
            let a = i as f64 * std::f64::consts::TAU / 100.0;
            text += &format!("v {} {} 0\n", a.cos(), a.sin());
        }
        text += "f";
        for i in 1..=100 {
            text += &format!(" {i}");
        }
        assert_eq!(read_str(&text).unwrap().polygons[0].len(), 100);
    }

    #[test]
    fn hostile_inputs() {
        let cases: Vec<Case> = vec![
            (String::new(), |e| matches!(e, ReadError::Empty)),
            (" \n\t\n".into(), |e| matches!(e, ReadError::Empty)),
            (TRIANGLE.into(), |e| matches!(e, ReadError::NoPolygons)),
            (format!("{TRIANGLE}f 1 2 0\n"), |e| {
                matches!(e, ReadError::ZeroIndex { line: 4 })
            }),
            (format!("{TRIANGLE}f 1 2 4\n"), |e| {
                matches!(
                    e,
                    ReadError::IndexOutOfRange {
                        line: 4,
                        index: 4,
                        vertex_count: 3
                    }
                )
            }),
            (format!("{TRIANGLE}f -1 -2 -4\n"), |e| {
                matches!(
                    e,
                    ReadError::IndexOutOfRange {
                        line: 4,
                        index: -4,
                        ..
                    }
                )
            }),
            (format!("{TRIANGLE}f 1 2 99999999999999\n"), |e| {
                matches!(e, ReadError::IndexOutOfRange { line: 4, .. })
            }),
            (format!("{TRIANGLE}f 1 2 99999999999999999999999\n"), |e| {
                matches!(e, ReadError::InvalidIndex { line: 4, .. })
            }),
            (format!("{TRIANGLE}f 1 2 x\n"), |e| {
                matches!(e, ReadError::InvalidIndex { line: 4, .. })
            }),
            (format!("{TRIANGLE}f 1 2 3/a\n"), |e| {
                matches!(e, ReadError::InvalidIndex { line: 4, .. })
            }),
            (format!("{TRIANGLE}f 1 2 3/1/1/1\n"), |e| {
                matches!(e, ReadError::InvalidIndex { line: 4, .. })
            }),
            (format!("{TRIANGLE}f 1 2\n"), |e| {
                matches!(e, ReadError::TooFewVertices { line: 4, count: 2 })
            }),
            (format!("{TRIANGLE}f\n"), |e| {
                matches!(e, ReadError::TooFewVertices { line: 4, count: 0 })
            }),
            ("v 0 0 nan\n".into(), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 1, .. })
            }),
            ("\nv 0 inf 0\n".into(), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 2, .. })
            }),
            ("v 1e400 0 0\n".into(), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 1, .. })
            }),
            ("v 0 0 zero\n".into(), |e| {
                matches!(e, ReadError::InvalidNumber { line: 1, .. })
            }),
            ("v 0 0 0 w\n".into(), |e| {
                matches!(e, ReadError::InvalidNumber { line: 1, .. })
            }),
            ("v 0 0\n".into(), |e| {
                matches!(
                    e,
                    ReadError::Missing {
                        line: 1,
                        what: "z coordinate"
                    }
                )
            }),
            ("v 0 \\\n 0 \\\n nan\n".into(), |e| {
                matches!(e, ReadError::NonFiniteCoordinate { line: 1, .. })
            }),
        ];
        for (text, expected) in cases {
            let e = read_str(&text).unwrap_err();
            assert!(expected(&e), "{text:?} gave {e:?}");
        }
    }

    #[test]
    fn error_messages_say_where() {
        let e = read_str(&format!("{TRIANGLE}f 1 2 4\n")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 4: vertex index 4 is out of range (3 vertices)"
        );
    }
}
