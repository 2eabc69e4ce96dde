//! Real-like files: a solid written as files from elsewhere hold it, for
//! tests and figures. [`place`] turns a soup about its centre and moves it
//! away from the origin ([`pose`] makes a reproducible turn and direction
//! from a seed); [`Encoding::write`] writes it as binary STL (float32) or
//! as OBJ or OFF text with a given number of significant digits.
//!
//! The offsets ([`Encoding::offset`]) are as far as the default input
//! tolerance reaches for each encoding ([`crate::tolerance`]): 50 diagonals
//! for float32, 10 for 7 digits, 2 for 6 digits. Tests:
//! `setback-output/tests/real_like.rs`; figures: `docs/real-files.md`.

use crate::{read_bytes, Format, PolygonSoup};
use glam::{DQuat, DVec3};
use std::fmt::Write;

/// How a file holds the coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Binary STL: float32, triangles.
    Stl,
    /// OBJ text with this many significant digits (at least 1).
    Obj(usize),
    /// OFF text with this many significant digits (at least 1).
    Off(usize),
}

/// The encodings of the real-like families: float32 STL, and OBJ and OFF
/// with 6 and 7 significant digits.
pub const ENCODINGS: [Encoding; 5] = [
    Encoding::Stl,
    Encoding::Obj(6),
    Encoding::Obj(7),
    Encoding::Off(6),
    Encoding::Off(7),
];

impl Encoding {
    /// How far from the origin, in diagonals, the default input tolerance
    /// reaches: 50 for float32, 10 for 7 digits or more, 2 for fewer.
    pub fn offset(self) -> f64 {
        match self {
            Encoding::Stl => 50.0,
            Encoding::Obj(d) | Encoding::Off(d) if d >= 7 => 10.0,
            _ => 2.0,
        }
    }

    /// The file's bytes and format.
    pub fn write(self, soup: &PolygonSoup) -> (Vec<u8>, Format) {
        let num = |x: f64, d: usize| format!("{:.*e}", d.max(1) - 1, x);
        let point =
            |v: &DVec3, d: usize| format!("{} {} {}", num(v.x, d), num(v.y, d), num(v.z, d));
        let mut s = String::new();
        match self {
            Encoding::Stl => (soup.to_stl_binary(), Format::Stl),
            Encoding::Obj(d) => {
                for v in &soup.vertices {
                    let _ = writeln!(s, "v {}", point(v, d));
                }
                for p in &soup.polygons {
                    let ids: Vec<String> = p.iter().map(|i| (i + 1).to_string()).collect();
                    let _ = writeln!(s, "f {}", ids.join(" "));
                }
                (s.into_bytes(), Format::Obj)
            }
            Encoding::Off(d) => {
                let _ = writeln!(s, "OFF\n{} {} 0", soup.vertices.len(), soup.polygons.len());
                for v in &soup.vertices {
                    let _ = writeln!(s, "{}", point(v, d));
                }
                for p in &soup.polygons {
                    let ids: Vec<String> = p.iter().map(u32::to_string).collect();
                    let _ = writeln!(s, "{} {}", p.len(), ids.join(" "));
                }
                (s.into_bytes(), Format::Off)
            }
        }
    }

    /// The soup as a file of this encoding holds it before it is placed:
    /// for STL, the soup's own triangles (triangulated where it was made;
    /// turning them afterwards keeps them triangles, as an exporter's are).
    pub fn as_made(self, soup: &PolygonSoup) -> PolygonSoup {
        match self {
            Encoding::Stl => read_bytes(soup.to_stl_ascii().as_bytes(), Format::Stl)
                .expect("a soup's own ASCII STL reads back"),
            _ => soup.clone(),
        }
    }

    /// `soup` as made, placed by `seed` ([`pose`]) `far` times this
    /// encoding's offset from the origin, and written: what a reader gets.
    pub fn real_like(self, soup: &PolygonSoup, seed: u64, far: f64) -> (Vec<u8>, Format) {
        let (rotation, direction) = pose(seed);
        self.write(&place(
            &self.as_made(soup),
            rotation,
            direction,
            far * self.offset(),
        ))
    }
}

/// `soup` turned by `rotation` about its bounding box's centre and moved
/// `offset` diagonals away from the origin along `direction`.
pub fn place(soup: &PolygonSoup, rotation: DQuat, direction: DVec3, offset: f64) -> PolygonSoup {
    let Some(b) = soup.bounding_box() else {
        return soup.clone();
    };
    let to = direction.normalize_or(DVec3::X) * offset * b.diagonal();
    let mut s = soup.clone();
    for v in &mut s.vertices {
        *v = rotation * (*v - b.center()) + to;
    }
    s
}

/// A rotation and a direction from `seed` (a small linear congruential
/// generator: the same seed gives the same pose everywhere).
pub fn pose(seed: u64) -> (DQuat, DVec3) {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let q = DQuat::from_xyzw(next(), next(), next(), next()).normalize();
    let d = DVec3::new(next(), next(), next());
    (q, if d.length() > 1e-3 { d } else { DVec3::X })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    #[test]
    fn encodings_write_what_they_say() {
        let cube = shapes::cube(1.0);
        let (bytes, format) =
            Encoding::Obj(3).write(&cube.clone().translated(DVec3::splat(0.123456)));
        assert_eq!(format, Format::Obj);
        let text = String::from_utf8(bytes).unwrap();
        assert!(text.starts_with("v 1.23e-1 1.23e-1 1.23e-1\n"), "{text}");
        let (bytes, format) = Encoding::Off(7).real_like(&cube, 3, 1.0);
        let read = read_bytes(&bytes, format).unwrap();
        let b = read.bounding_box().unwrap();
        // 10 diagonals away (the diagonal of a turned cube's box is larger).
        assert!(b.center().length() > 9.0 * 3f64.sqrt(), "{:?}", b.center());
        let (bytes, format) = Encoding::Stl.real_like(&cube, 3, 1.0);
        assert_eq!(read_bytes(&bytes, format).unwrap().polygons.len(), 12);
        assert_eq!(pose(7), pose(7));
        assert_ne!(pose(7), pose(8));
    }
}
