//! Which sides the vertex blend's S-patch has, in order around the vertex.
//!
//! Going counter-clockwise seen from outside: edge 0's section arc, then the
//! side or sides of face 0, edge 1's arc, and so on; `m = edges + face sides`.

/// Which part of a face a face side is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FacePart {
    /// The whole face: one spring curve from edge k's blend to edge k+1's.
    Whole,
    /// Two-sided face, first side: along edge k's contact line to the crossing.
    ToCrossing,
    /// Two-sided face, second side: from the crossing along edge k+1's contact line.
    FromCrossing,
}

/// One side of the S-patch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Meets edge blend `k` along its section at the setback.
    Edge(usize),
    /// Meets face `face` (a plane).
    Face {
        /// The face.
        face: usize,
        /// Which part of it.
        part: FacePart,
    },
}

/// The sides of the S-patch in order (side `s` joins domain corners `s`, `s+1`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SidePlan {
    /// The sides, counter-clockwise.
    pub sides: Vec<Side>,
}

impl SidePlan {
    /// The plan for `two_sided[k]` telling whether face k gets two sides.
    pub fn new(two_sided: &[bool]) -> Self {
        let mut sides = Vec::new();
        for (k, &two) in two_sided.iter().enumerate() {
            sides.push(Side::Edge(k));
            if two {
                sides.push(Side::Face {
                    face: k,
                    part: FacePart::ToCrossing,
                });
                sides.push(Side::Face {
                    face: k,
                    part: FacePart::FromCrossing,
                });
            } else {
                sides.push(Side::Face {
                    face: k,
                    part: FacePart::Whole,
                });
            }
        }
        SidePlan { sides }
    }

    /// Number of sides `m`.
    pub fn len(&self) -> usize {
        self.sides.len()
    }

    /// Whether there are no sides.
    pub fn is_empty(&self) -> bool {
        self.sides.is_empty()
    }

    /// The side index of edge `k`.
    pub fn edge_side(&self, k: usize) -> usize {
        self.sides
            .iter()
            .position(|&s| s == Side::Edge(k))
            .expect("every edge has a side")
    }

    /// Whether face `k` has two sides.
    pub fn is_two_sided(&self, k: usize) -> bool {
        self.sides.contains(&Side::Face {
            face: k,
            part: FacePart::ToCrossing,
        })
    }
}
