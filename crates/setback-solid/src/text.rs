//! Helpers shared by the text readers (OBJ, OFF, ASCII STL): numbered lines
//! and number parsing with errors that name the line.

use crate::ReadError;
use std::borrow::Cow;

/// The UTF-8 byte order mark some editors put at the start of text files.
pub(crate) const BOM: &[u8] = b"\xEF\xBB\xBF";

/// The lines of `bytes`, numbered from 1, without their `\n` or `\r\n`
/// (or `\r` alone, in files with no `\n` at all), after any byte order mark.
///
/// Bytes that are not UTF-8 are replaced (they can only be in comments or
/// names; in a number they make it unparsable and the error names the line).
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, Cow<'_, str>)> {
    let bytes = bytes.strip_prefix(BOM).unwrap_or(bytes);
    let end = if bytes.contains(&b'\n') { b'\n' } else { b'\r' };
    bytes
        .split(move |&b| b == end)
        .enumerate()
        .map(|(i, line)| {
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            (i + 1, String::from_utf8_lossy(line))
        })
}

/// Whether the input has nothing but white space.
pub(crate) fn is_blank(bytes: &[u8]) -> bool {
    bytes.iter().all(|b| b.is_ascii_whitespace())
}

/// The token for an error message, cut to a readable length.
pub(crate) fn excerpt(token: &str) -> String {
    const MAX: usize = 40;
    match token.char_indices().nth(MAX) {
        Some((end, _)) => format!("{}...", &token[..end]),
        None => token.to_owned(),
    }
}

/// Parses any number (NaN and infinities included).
pub(crate) fn number(token: &str, line: usize) -> Result<f64, ReadError> {
    token.parse().map_err(|_| ReadError::InvalidNumber {
        line,
        token: excerpt(token),
    })
}

/// Parses a coordinate: a finite number.
pub(crate) fn coordinate(token: &str, line: usize) -> Result<f64, ReadError> {
    let x = number(token, line)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ReadError::NonFiniteCoordinate {
            line,
            token: excerpt(token),
        })
    }
}

/// Parses three coordinates (x, y, z) from `tokens`.
pub(crate) fn point<'a>(
    tokens: &mut impl Iterator<Item = &'a str>,
    line: usize,
) -> Result<glam::DVec3, ReadError> {
    let mut xyz = [0.0; 3];
    for (c, what) in xyz
        .iter_mut()
        .zip(["x coordinate", "y coordinate", "z coordinate"])
    {
        let token = tokens.next().ok_or(ReadError::Missing { line, what })?;
        *c = coordinate(token, line)?;
    }
    Ok(glam::DVec3::from_array(xyz))
}

/// Formats a float so that it reads back bit for bit, without the hundreds of
/// digits plain `{}` prints for very large or small magnitudes.
pub(crate) fn fmt_f64(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-5..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_numbered_and_stripped() {
        let l: Vec<_> = lines(b"a\r\nb\n\xffc").collect();
        assert_eq!(l[0], (1, Cow::Borrowed("a")));
        assert_eq!(l[1], (2, Cow::Borrowed("b")));
        assert_eq!(l[2].0, 3);
        assert!(l[2].1.ends_with('c'));
    }

    #[test]
    fn byte_order_mark_and_old_mac_line_ends() {
        let l: Vec<_> = lines(b"\xEF\xBB\xBFv 1\rv 2\r")
            .map(|(n, l)| (n, l.into_owned()))
            .collect();
        assert_eq!(l[0], (1, "v 1".to_owned()));
        assert_eq!(l[1], (2, "v 2".to_owned()));
    }

    #[test]
    fn coordinates() {
        assert_eq!(coordinate("-1.5e3", 1).unwrap(), -1500.0);
        assert!(matches!(
            coordinate("nan", 4),
            Err(ReadError::NonFiniteCoordinate { line: 4, .. })
        ));
        assert!(matches!(
            coordinate("1e400", 4),
            Err(ReadError::NonFiniteCoordinate { .. })
        ));
        assert!(matches!(
            coordinate("-inf", 4),
            Err(ReadError::NonFiniteCoordinate { .. })
        ));
        assert!(matches!(
            coordinate("1,5", 2),
            Err(ReadError::InvalidNumber { line: 2, .. })
        ));
    }

    #[test]
    fn floats_round_trip() {
        for x in [
            0.0,
            -0.0,
            1.0,
            0.1,
            -2.5e-7,
            1e300,
            5e-324,
            f64::MAX,
            123456.789,
        ] {
            assert_eq!(
                fmt_f64(x).parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{x}"
            );
        }
        assert_eq!(fmt_f64(1e300), "1e300");
        assert_eq!(fmt_f64(0.5), "0.5");
    }

    #[test]
    fn excerpts_are_short() {
        assert_eq!(excerpt("abc"), "abc");
        assert_eq!(excerpt(&"é".repeat(100)).chars().count(), 43);
    }
}
