//! [`BoundingBox`]: the axis-aligned box around a set of points.

use glam::DVec3;

/// An axis-aligned box, `min <= max` component-wise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingBox {
    /// The corner with the smallest coordinates.
    pub min: DVec3,
    /// The corner with the largest coordinates.
    pub max: DVec3,
}

impl BoundingBox {
    /// The smallest box containing all `points`, or `None` when there are none.
    ///
    /// ```
    /// use glam::DVec3;
    /// use setback_solid::BoundingBox;
    /// let b = BoundingBox::from_points([DVec3::ZERO, DVec3::new(3.0, 4.0, 0.0)]).unwrap();
    /// assert_eq!(b.diagonal(), 5.0);
    /// ```
    pub fn from_points(points: impl IntoIterator<Item = DVec3>) -> Option<BoundingBox> {
        let mut points = points.into_iter();
        let first = points.next()?;
        let mut b = BoundingBox {
            min: first,
            max: first,
        };
        for p in points {
            b.min = b.min.min(p);
            b.max = b.max.max(p);
        }
        Some(b)
    }

    /// Edge lengths of the box.
    pub fn size(&self) -> DVec3 {
        self.max - self.min
    }

    /// Length of the box's diagonal: the "size" tolerances are relative to.
    pub fn diagonal(&self) -> f64 {
        self.size().length()
    }

    /// The centre of the box.
    pub fn center(&self) -> DVec3 {
        (self.min + self.max) * 0.5
    }

    /// Whether `p` lies in the box (boundary included).
    pub fn contains(&self, p: DVec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_has_no_box() {
        assert_eq!(BoundingBox::from_points([]), None);
    }

    #[test]
    fn box_of_points() {
        let b = BoundingBox::from_points([
            DVec3::new(1.0, -2.0, 3.0),
            DVec3::new(-1.0, 2.0, 0.0),
            DVec3::new(0.0, 0.0, 5.0),
        ])
        .unwrap();
        assert_eq!(b.min, DVec3::new(-1.0, -2.0, 0.0));
        assert_eq!(b.max, DVec3::new(1.0, 2.0, 5.0));
        assert_eq!(b.center(), DVec3::new(0.0, 0.0, 2.5));
        assert!(b.contains(DVec3::new(0.0, 0.0, 0.0)));
        assert!(!b.contains(DVec3::new(0.0, 0.0, -0.1)));
    }
}
