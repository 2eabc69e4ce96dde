//! Reading polygon files: [`Format`], [`read_path`], [`read_bytes`] and the
//! [`ReadError`] every reader returns.
//!
//! The readers never panic, never loop without progress, and never allocate
//! more than a small multiple of the input's size, whatever the bytes are:
//! counts declared in headers are checked against what the rest of the file
//! can hold before anything is reserved for them.

use crate::{obj, off, stl, PolygonSoup, SourceMap};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A polygon file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Wavefront OBJ (text).
    Obj,
    /// Object File Format (text).
    Off,
    /// Stereolithography, ASCII or binary (told apart by content).
    Stl,
}

impl Format {
    /// The format a file extension names (`"obj"`, `"off"`, `"stl"`, any case).
    pub fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "obj" => Some(Format::Obj),
            "off" => Some(Format::Off),
            "stl" => Some(Format::Stl),
            _ => None,
        }
    }

    /// The format a path's extension names.
    pub fn from_path(path: &Path) -> Option<Format> {
        Format::from_extension(path.extension()?.to_str()?)
    }
}

/// Reads the polygon file at `path`, choosing the reader by its extension.
pub fn read_path(path: &Path) -> Result<PolygonSoup, ReadError> {
    read_path_mapped(path).map(|(soup, _)| soup)
}

/// [`read_path`], with where each vertex and polygon is in the file.
pub fn read_path_mapped(path: &Path) -> Result<(PolygonSoup, SourceMap), ReadError> {
    let format = Format::from_path(path).ok_or_else(|| ReadError::UnknownFormat {
        path: path.to_owned(),
    })?;
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_owned(),
        source,
    })?;
    read_bytes_mapped(&bytes, format)
}

/// Reads polygon file contents in the given format.
///
/// ```
/// use setback_solid::{read_bytes, Format};
/// let soup = read_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", Format::Obj).unwrap();
/// assert_eq!(soup.polygons, vec![vec![0, 1, 2]]);
/// ```
pub fn read_bytes(bytes: &[u8], format: Format) -> Result<PolygonSoup, ReadError> {
    read_bytes_mapped(bytes, format).map(|(soup, _)| soup)
}

/// [`read_bytes`], with where each vertex and polygon is in the file
/// ([`SourceMap`]).
pub fn read_bytes_mapped(
    bytes: &[u8],
    format: Format,
) -> Result<(PolygonSoup, SourceMap), ReadError> {
    match format {
        Format::Obj => obj::read_mapped(bytes),
        Format::Off => off::read_mapped(bytes),
        Format::Stl => stl::read_mapped(bytes),
    }
}

/// Why a file could not be read, and where.
///
/// Text formats name the 1-based line; binary STL names the triangle (counted
/// from 0) and the byte offset.
#[derive(Debug, Error)]
pub enum ReadError {
    /// The file could not be read from disk.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// [`read_path`] got an extension other than obj, off or stl.
    #[error("{}: unknown file type (expected extension .obj, .off or .stl)", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The file has no bytes, or only white space.
    #[error("the file is empty")]
    Empty,
    /// The file is well formed but defines no polygon.
    #[error("the file defines no polygons")]
    NoPolygons,
    /// A token that should be a number is not one.
    #[error("line {line}: cannot read {token:?} as a number")]
    InvalidNumber {
        /// 1-based line.
        line: usize,
        /// The offending text (shortened if long).
        token: String,
    },
    /// A coordinate is NaN or infinite (or too large for a 64-bit float, like 1e400).
    #[error("line {line}: coordinate {token:?} is not a finite number")]
    NonFiniteCoordinate {
        /// 1-based line.
        line: usize,
        /// The offending text (shortened if long).
        token: String,
    },
    /// A token that should be a vertex index is not an integer.
    #[error("line {line}: cannot read {token:?} as a vertex index")]
    InvalidIndex {
        /// 1-based line.
        line: usize,
        /// The offending text (shortened if long).
        token: String,
    },
    /// OBJ vertex index 0 (OBJ counts from 1; negative indices count back from the last vertex).
    #[error("line {line}: vertex index 0 is invalid (OBJ indices start at 1)")]
    ZeroIndex {
        /// 1-based line.
        line: usize,
    },
    /// A vertex index refers to no vertex.
    #[error("line {line}: vertex index {index} is out of range ({vertex_count} vertices)")]
    IndexOutOfRange {
        /// 1-based line.
        line: usize,
        /// The index as written in the file.
        index: i64,
        /// How many vertices there are to refer to (for OBJ negative
        /// indices: how many were defined before this line).
        vertex_count: usize,
    },
    /// A polygon with fewer than three vertices.
    #[error("line {line}: a polygon needs at least 3 vertices, this one has {count}")]
    TooFewVertices {
        /// 1-based line.
        line: usize,
        /// How many it has.
        count: usize,
    },
    /// Something required is missing at the end of a line or of the file.
    #[error("line {line}: missing {what}")]
    Missing {
        /// 1-based line (the last line when the file ends early).
        line: usize,
        /// What was expected.
        what: &'static str,
    },
    /// A keyword other than the one the format requires here.
    #[error("line {line}: expected {expected}, found {found:?}")]
    UnexpectedToken {
        /// 1-based line.
        line: usize,
        /// What the format requires here.
        expected: &'static str,
        /// What the file has (shortened if long).
        found: String,
    },
    /// The first line of an OFF file is neither an OFF header nor the counts.
    #[error("line {line}: expected an OFF header, found {found:?}")]
    MissingHeader {
        /// 1-based line.
        line: usize,
        /// What the file has (shortened if long).
        found: String,
    },
    /// An OFF variant this reader does not handle (4OFF, nOFF, OFF BINARY).
    #[error("line {line}: unsupported OFF variant {header:?}")]
    UnsupportedVariant {
        /// 1-based line.
        line: usize,
        /// The header as written.
        header: String,
    },
    /// An element count is not a non-negative integer.
    #[error("line {line}: cannot read {token:?} as a count")]
    InvalidCount {
        /// 1-based line.
        line: usize,
        /// The offending text (shortened if long).
        token: String,
    },
    /// A header declares more elements than the rest of the file has lines for.
    #[error(
        "line {line}: the header declares {declared} {what} but only {available} lines follow"
    )]
    CountExceedsFile {
        /// 1-based line of the header.
        line: usize,
        /// `"vertices"` or `"faces"`.
        what: &'static str,
        /// The declared count.
        declared: u64,
        /// How many non-empty lines are left for them.
        available: usize,
    },
    /// More vertices than 32-bit indices can address.
    #[error("line {line}: more than 2^32 - 1 vertices")]
    TooManyVertices {
        /// 1-based line.
        line: usize,
    },
    /// Not ASCII STL (no `solid` at the start) and shorter than a binary STL header.
    #[error("not an ASCII STL (does not begin with \"solid\") and too short for a binary STL: {len} bytes, the header alone needs 84")]
    StlTooShort {
        /// File length in bytes.
        len: usize,
    },
    /// A binary STL whose triangle count needs more bytes than the file has.
    #[error("binary STL declares {declared} triangles ({expected_len} bytes) but has {len} bytes: triangle {first_incomplete} at byte {offset} is cut off")]
    StlTruncated {
        /// Triangle count in the header.
        declared: u64,
        /// Bytes the header's count needs: 84 + 50 per triangle.
        expected_len: u64,
        /// Bytes in the file.
        len: u64,
        /// Index (from 0) of the first triangle that is incomplete.
        first_incomplete: u64,
        /// Byte offset where that triangle starts.
        offset: u64,
    },
    /// A binary STL with bytes after the last declared triangle.
    #[error("binary STL declares {declared} triangles ({expected_len} bytes) but has {len} bytes: {} bytes follow the last triangle", len - expected_len)]
    StlTrailingBytes {
        /// Triangle count in the header.
        declared: u64,
        /// Bytes the header's count needs: 84 + 50 per triangle.
        expected_len: u64,
        /// Bytes in the file.
        len: u64,
    },
    /// A binary STL vertex coordinate is NaN or infinite.
    #[error("binary STL triangle {triangle} (byte {offset}): coordinate {value} is not finite")]
    StlNonFinite {
        /// Index of the triangle, from 0.
        triangle: u64,
        /// Byte offset of the coordinate.
        offset: u64,
        /// Its value.
        value: f32,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.STL")), Some(Format::Stl));
        assert_eq!(Format::from_path(Path::new("x.obj")), Some(Format::Obj));
        assert_eq!(Format::from_path(Path::new("x.off")), Some(Format::Off));
        assert_eq!(Format::from_path(Path::new("x.ply")), None);
        assert_eq!(Format::from_path(Path::new("noext")), None);
    }

    #[test]
    fn read_path_errors() {
        let e = read_path(Path::new("model.ply")).unwrap_err();
        assert!(matches!(e, ReadError::UnknownFormat { .. }), "{e}");
        let e = read_path(Path::new("/nonexistent/dir/model.obj")).unwrap_err();
        assert!(matches!(e, ReadError::Io { .. }), "{e}");
        assert!(e.to_string().contains("/nonexistent/dir/model.obj"));
    }

    #[test]
    fn read_path_reads_a_file() {
        let dir = std::env::temp_dir().join(format!("setback-solid-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("cube.off");
        let cube = crate::shapes::cube(1.0);
        std::fs::write(&path, cube.to_off_string()).unwrap();
        let read = read_path(&path).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(read, cube);
    }

    #[test]
    fn every_format_round_trips_to_the_same_solid() {
        let shapes = [
            crate::shapes::cube(1.0),
            crate::shapes::l_bracket(3.0, 2.0, 0.5, 1.0),
            crate::shapes::plate_with_post(4.0, 1.0, 2.0, 3.0),
            crate::shapes::menger_sponge(1),
            crate::shapes::box_grid(2, 1.0, 1.0),
        ];
        let shape_of = |s: &crate::Solid| {
            (
                s.vertices().len(),
                s.edges().len(),
                s.faces().len(),
                s.hole_count(),
            )
        };
        for soup in shapes {
            let expected = shape_of(&crate::Solid::from_soup(&soup).unwrap());
            let files = [
                (Format::Obj, soup.to_obj_string().into_bytes()),
                (Format::Off, soup.to_off_string().into_bytes()),
                (Format::Stl, soup.to_stl_ascii().into_bytes()),
                (Format::Stl, soup.to_stl_binary()),
            ];
            for (format, bytes) in files {
                let read = read_bytes(&bytes, format).unwrap();
                let solid = crate::Solid::from_soup(&read).unwrap();
                assert_eq!(shape_of(&solid), expected, "{format:?}");
                // CRLF line ends read the same.
                if format != Format::Stl || !stl::is_binary(&bytes) {
                    let crlf = String::from_utf8(bytes).unwrap().replace('\n', "\r\n");
                    assert_eq!(read_bytes(crlf.as_bytes(), format).unwrap(), read);
                }
            }
        }
    }

    /// Reader and builder speed on a Menger sponge of level 3: run with
    /// `cargo test -p setback-solid --release throughput -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn throughput() {
        use std::time::Instant;
        let soup = crate::shapes::menger_sponge(3);
        let files = [
            ("obj", Format::Obj, soup.to_obj_string().into_bytes()),
            ("off", Format::Off, soup.to_off_string().into_bytes()),
            ("stl ascii", Format::Stl, soup.to_stl_ascii().into_bytes()),
            ("stl binary", Format::Stl, soup.to_stl_binary()),
        ];
        for (name, format, bytes) in files {
            let t = Instant::now();
            let read = read_bytes(&bytes, format).unwrap();
            let s = t.elapsed().as_secs_f64();
            println!(
                "{name:>10}: {:7.1} MB in {:6.3} s = {:6.1} MB/s ({} polygons)",
                bytes.len() as f64 / 1e6,
                s,
                bytes.len() as f64 / 1e6 / s,
                read.polygons.len()
            );
        }
        let t = Instant::now();
        let solid = crate::Solid::from_soup(&soup).unwrap();
        println!(
            "build: {} polygons -> {} faces in {:.3} s",
            soup.polygons.len(),
            solid.faces().len(),
            t.elapsed().as_secs_f64()
        );
    }

    mod fuzz {
        //! Readers (and the builder, on whatever they accept) must return, not
        //! panic or hang, on any bytes.
        use super::*;
        use crate::{shapes, Solid};
        use proptest::prelude::*;

        /// Bytes that steer parsers into their interesting branches.
        const SNIPPETS: &[&[u8]] = &[
            b" ",
            b"\n",
            b"\r\n",
            b"\\\n",
            b"#",
            b"/",
            b"//",
            b"-",
            b"-1",
            b"0",
            b"9",
            b".",
            b"e400",
            b"nan",
            b"inf",
            b"f ",
            b"v ",
            b"OFF",
            b"4294967295",
            b"99999999999",
            b"solid",
            b"facet",
            b"vertex",
            b"endloop",
            b"endfacet",
            b"endsolid",
            b"\0",
            b"\xff",
        ];

        fn valid_files() -> Vec<(Format, Vec<u8>)> {
            let cube = shapes::cube(1.0);
            let bracket = shapes::l_bracket(3.0, 2.0, 0.5, 1.0);
            let pyramid = shapes::regular_pyramid(5, 1.0, 1.0);
            vec![
                (Format::Obj, cube.to_obj_string().into_bytes()),
                (Format::Obj, bracket.to_obj_string().into_bytes()),
                (Format::Off, pyramid.to_off_string().into_bytes()),
                (Format::Off, cube.to_off_string().into_bytes()),
                (Format::Stl, cube.to_stl_ascii().into_bytes()),
                (Format::Stl, cube.to_stl_binary()),
                (Format::Stl, pyramid.to_stl_binary()),
            ]
        }

        /// Reads with every reader; builds a solid from what parses.
        fn exercise(bytes: &[u8]) {
            for format in [Format::Obj, Format::Off, Format::Stl] {
                if let Ok(soup) = read_bytes(bytes, format) {
                    let _ = Solid::from_soup(&soup);
                }
            }
        }

        #[derive(Debug, Clone)]
        enum Mutation {
            Replace(usize, u8),
            Insert(usize, usize),
            Delete(usize, usize),
            Truncate(usize),
        }

        fn mutation() -> impl Strategy<Value = Mutation> {
            prop_oneof![
                (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Replace(i, b)),
                (any::<usize>(), 0..SNIPPETS.len()).prop_map(|(i, s)| Mutation::Insert(i, s)),
                (any::<usize>(), 1usize..8).prop_map(|(i, n)| Mutation::Delete(i, n)),
                any::<usize>().prop_map(Mutation::Truncate),
            ]
        }

        fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
            let at = |i: usize, len: usize| if len == 0 { 0 } else { i % len };
            match *m {
                Mutation::Replace(i, b) if !bytes.is_empty() => {
                    let i = at(i, bytes.len());
                    bytes[i] = b;
                }
                Mutation::Insert(i, s) => {
                    let i = at(i, bytes.len() + 1);
                    bytes.splice(i..i, SNIPPETS[s].iter().copied());
                }
                Mutation::Delete(i, n) if !bytes.is_empty() => {
                    let i = at(i, bytes.len());
                    bytes.drain(i..(i + n).min(bytes.len()));
                }
                Mutation::Truncate(n) => bytes.truncate(at(n, bytes.len() + 1)),
                _ => {}
            }
        }

        proptest! {
            #![proptest_config(ProptestConfig { failure_persistence: None, ..ProptestConfig::default() })]

            #[test]
            fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
                exercise(&bytes);
            }

            #[test]
            fn random_tokens_never_panic(parts in proptest::collection::vec(0..SNIPPETS.len(), 0..60)) {
                let bytes: Vec<u8> = parts.iter().flat_map(|&s| SNIPPETS[s].iter().copied()).collect();
                exercise(&bytes);
            }

            #[test]
            fn mutated_files_never_panic(
                file in 0usize..7,
                mutations in proptest::collection::vec(mutation(), 1..6),
            ) {
                let (format, mut bytes) = valid_files().swap_remove(file);
                for m in &mutations {
                    apply(&mut bytes, m);
                }
                if let Ok(soup) = read_bytes(&bytes, format) {
                    let _ = Solid::from_soup(&soup);
                }
                exercise(&bytes);
            }

            #[test]
            fn binary_stl_counts_are_checked(count in any::<u32>(), triangles in 0usize..4) {
                let mut bytes = shapes::cube(1.0).to_stl_binary();
                bytes.truncate(84 + 50 * triangles);
                bytes[80..84].copy_from_slice(&count.to_le_bytes());
                let result = stl::read(&bytes);
                prop_assert_eq!(result.is_ok(), count as usize == triangles && triangles > 0);
            }
        }
    }
}
