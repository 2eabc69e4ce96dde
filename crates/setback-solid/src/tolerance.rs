//! The input tolerance: the one length that says when two points of a file
//! are the same point and when a point lies on a plane or a line. Vertex
//! welding, coplanar merging, planarity, collinear corners and healing
//! ([`crate::heal`]) all ask [`InputTolerance`], nothing else.
//!
//! No file is exact: binary STL stores float32, text formats a handful of
//! digits. The default ([`InputTolerance::from_points`]) is derived from the
//! coordinates themselves:
//!
//! - the *quantum* of the file: the float32 spacing at the largest
//!   coordinate magnitude, or, where no coordinate has more than
//!   [`MAX_TEXT_DIGITS`] significant digits (a text file written with a
//!   handful of digits), one unit in the last written digit of the largest
//!   coordinate, whichever is larger;
//! - `T = PER_QUANTUM * quantum`, at least [`MIN_RELATIVE`] and at most
//!   [`MAX_RELATIVE`] of the model's size (the bounding box's longest side).
//!
//! A coordinate is off by at most half a quantum, so a corner by at most
//! `sqrt(3)/2` quanta and a plane fitted through corners by about as much:
//! [`PER_QUANTUM`] = 4 covers both with room. The cap keeps a hand-written
//! file ("1 0 0": one digit) from getting a tolerance of its own size; the
//! floor is double-precision arithmetic. Evidence: the `real_like` tests
//! (float32 STL, OBJ/OFF at 6 and 7 digits, rotated and moved away from the
//! origin).

use glam::DVec3;

/// Tolerance per quantum of the file.
pub const PER_QUANTUM: f64 = 4.0;
/// The least default tolerance, as a fraction of the model's size.
pub const MIN_RELATIVE: f64 = 1e-9;
/// The largest default tolerance, as a fraction of the model's size.
pub const MAX_RELATIVE: f64 = 1e-4;
/// Coordinates of at most this many significant digits are read as decimal
/// text of that precision; more digits are binary (float32 or double).
pub const MAX_TEXT_DIGITS: usize = 8;

/// The length below which two points are the same and a point lies on a
/// plane or line (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputTolerance {
    /// The tolerance, in model units.
    pub length: f64,
    /// How it was chosen.
    pub origin: ToleranceOrigin,
}

/// Where an [`InputTolerance`] comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ToleranceOrigin {
    /// Given by the caller (`--input-tolerance`).
    Given,
    /// Derived from the coordinates.
    Derived {
        /// The file's quantum (see the [module docs](self)).
        quantum: f64,
        /// Significant digits of the most precise coordinate, if text-like.
        digits: Option<usize>,
    },
}

impl InputTolerance {
    /// A tolerance given by the caller.
    pub fn given(length: f64) -> InputTolerance {
        InputTolerance {
            length,
            origin: ToleranceOrigin::Given,
        }
    }

    /// The default for a model with these vertex positions (finite, not
    /// empty; see the [module docs](self) for the rule).
    pub fn from_points(points: &[DVec3]) -> InputTolerance {
        let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
        let mut digits = 0;
        for p in points {
            lo = lo.min(*p);
            hi = hi.max(*p);
            // Past the text limit the count no longer matters.
            if digits <= MAX_TEXT_DIGITS {
                for c in p.to_array() {
                    digits = digits.max(significant_digits(c));
                }
            }
        }
        let size = (hi - lo).max_element().max(0.0);
        let extent = lo.abs().max(hi.abs()).max_element();
        let text = (digits > 0 && digits <= MAX_TEXT_DIGITS).then_some(digits);
        let decimal = text.map_or(0.0, |d| last_digit_unit(extent, d));
        let quantum = float32_spacing(extent).max(decimal);
        let length = (PER_QUANTUM * quantum).clamp(MIN_RELATIVE * size, MAX_RELATIVE * size);
        InputTolerance {
            length,
            origin: ToleranceOrigin::Derived {
                quantum,
                digits: text,
            },
        }
    }

    /// Whether `a` and `b` are the same point.
    pub fn same_point(&self, a: DVec3, b: DVec3) -> bool {
        a.distance(b) <= self.length
    }

    /// Whether `p` lies on the plane `normal · x = offset` (`normal` unit).
    pub fn on_plane(&self, normal: DVec3, offset: f64, p: DVec3) -> bool {
        (normal.dot(p) - offset).abs() <= self.length
    }

    /// Whether `p` lies on the line through `a` and `b` (`a != b`).
    pub fn on_line(&self, a: DVec3, b: DVec3, p: DVec3) -> bool {
        (b - a).cross(p - a).length() <= self.length * (b - a).length()
    }

    /// Whether a length is zero.
    pub fn is_zero(&self, length: f64) -> bool {
        length <= self.length
    }
}

/// The spacing of float32 numbers at magnitude `x` (0 for 0).
pub fn float32_spacing(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return 0.0;
    }
    2f64.powi(x.abs().log2().floor() as i32 - 23)
}

/// Significant digits of the shortest decimal that reads back as `x` (0 for 0).
fn significant_digits(x: f64) -> usize {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let s = format!("{:e}", x.abs());
    let mantissa = s.split('e').next().unwrap_or("");
    mantissa.chars().filter(char::is_ascii_digit).count()
}

/// One unit in the last of `digits` significant digits of `x`.
fn last_digit_unit(x: f64, digits: usize) -> f64 {
    if x == 0.0 {
        return 0.0;
    }
    10f64.powi(x.abs().log10().floor() as i32 + 1 - digits as i32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digits_and_spacing() {
        assert_eq!(significant_digits(0.809017), 6);
        assert_eq!(significant_digits(-12.5), 3);
        assert_eq!(significant_digits(0.1 + 0.2), 17);
        assert!(significant_digits(f64::from(19.999998f32)) > MAX_TEXT_DIGITS);
        assert_eq!(float32_spacing(1.0), 2f64.powi(-23));
        assert_eq!(float32_spacing(2.0e4), 2f64.powi(14 - 23));
        assert!((last_digit_unit(12.3456, 6) - 1e-4).abs() < 1e-18);
    }

    #[test]
    fn derived_tolerances() {
        // Double-precision coordinates: the float32 spacing.
        let exact = [DVec3::ZERO, DVec3::new(0.1 + 0.2, 1.0, 1.0 / 3.0)];
        let t = InputTolerance::from_points(&exact);
        assert_eq!(t.length, PER_QUANTUM * float32_spacing(1.0));
        // Six digits around 10: a unit of 1e-4.
        let text = [DVec3::new(10.1234, 0.0, 0.0), DVec3::new(12.3456, 5.0, 5.0)];
        let t = InputTolerance::from_points(&text);
        assert!((t.length - 4e-4).abs() < 1e-12, "{t:?}");
        // One digit: capped at a part of the size.
        let cube = [DVec3::ZERO, DVec3::ONE];
        assert_eq!(InputTolerance::from_points(&cube).length, MAX_RELATIVE);
    }

    #[test]
    fn same_point_plane_and_line() {
        let t = InputTolerance::given(1e-3);
        assert!(t.same_point(DVec3::ZERO, DVec3::new(1e-3, 0.0, 0.0)));
        assert!(!t.same_point(DVec3::ZERO, DVec3::new(2e-3, 0.0, 0.0)));
        assert!(t.on_plane(DVec3::Z, 1.0, DVec3::new(5.0, 5.0, 1.0005)));
        assert!(!t.on_plane(DVec3::Z, 1.0, DVec3::new(5.0, 5.0, 1.002)));
        assert!(t.on_line(DVec3::ZERO, DVec3::X, DVec3::new(0.5, 5e-4, 0.0)));
        assert!(!t.on_line(DVec3::ZERO, DVec3::X, DVec3::new(0.5, 5e-3, 0.0)));
    }
}
