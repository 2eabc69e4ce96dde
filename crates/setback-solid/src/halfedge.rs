//! Half-edges over a polygon soup: twins found by vertex pairs, and the
//! topological checks a closed 2-manifold surface must pass (no open edge,
//! no edge with three or more polygons, consistent orientation, one fan of
//! polygons around each vertex).

use crate::SolidError;
use std::ops::Range;

/// Half-edges of indexed polygons. Polygon `p`'s half-edges are the range
/// [`HalfEdges::of_polygon`], in the polygon's corner order; half-edge `h`
/// runs from `origin[h]` to `origin[next[h]]` with its polygon on the left
/// (seen from outside).
pub(crate) struct HalfEdges {
    pub origin: Vec<u32>,
    pub polygon: Vec<u32>,
    pub next: Vec<u32>,
    pub prev: Vec<u32>,
    /// The opposite half-edge, in the polygon on the other side.
    pub twin: Vec<u32>,
    polygon_start: Vec<u32>,
}

impl HalfEdges {
    /// Links the polygons' half-edges into twins, failing on the first edge
    /// (in order of vertex pair) that is open, non-manifold or traversed
    /// twice in the same direction, then on the first non-manifold vertex.
    ///
    /// Polygons must have at least 3 corners and no repeated vertex.
    pub fn build(polygons: &[Vec<u32>], vertex_count: usize) -> Result<HalfEdges, SolidError> {
        let total: usize = polygons.iter().map(Vec::len).sum();
        let mut he = HalfEdges {
            origin: Vec::with_capacity(total),
            polygon: Vec::with_capacity(total),
            next: Vec::with_capacity(total),
            prev: Vec::with_capacity(total),
            twin: vec![u32::MAX; total],
            polygon_start: Vec::with_capacity(polygons.len() + 1),
        };
        for (p, corners) in polygons.iter().enumerate() {
            let start = he.origin.len() as u32;
            let n = corners.len() as u32;
            he.polygon_start.push(start);
            for (k, &v) in corners.iter().enumerate() {
                let k = k as u32;
                he.origin.push(v);
                he.polygon.push(p as u32);
                he.next.push(start + (k + 1) % n);
                he.prev.push(start + (k + n - 1) % n);
            }
        }
        he.polygon_start.push(he.origin.len() as u32);
        he.link_twins()?;
        he.check_vertex_fans(vertex_count)?;
        Ok(he)
    }

    /// Number of half-edges.
    pub fn len(&self) -> usize {
        self.origin.len()
    }

    /// End vertex of half-edge `h`.
    pub fn target(&self, h: u32) -> u32 {
        self.origin[self.next[h as usize] as usize]
    }

    /// The half-edges of polygon `p`.
    pub fn of_polygon(&self, p: u32) -> Range<u32> {
        self.polygon_start[p as usize]..self.polygon_start[p as usize + 1]
    }

    /// The next half-edge leaving `origin[h]`, counter-clockwise seen from
    /// outside: the twin of the half-edge that arrives at it in `h`'s polygon.
    pub fn rotate(&self, h: u32) -> u32 {
        self.twin[self.prev[h as usize] as usize]
    }

    /// Pairs half-edges into twins. Of several defects, the first (in
    /// order of vertex pair) of the most telling kind is reported: a
    /// non-manifold edge, else an open edge, else an orientation conflict.
    fn link_twins(&mut self) -> Result<(), SolidError> {
        // Sort half-edges by their unordered vertex pair: equal pairs are adjacent.
        let key = |h: usize| {
            let (a, b) = (self.origin[h], self.target(h as u32));
            ((a.min(b) as u64) << 32) | a.max(b) as u64
        };
        let mut order: Vec<(u64, u32)> = (0..self.len()).map(|h| (key(h), h as u32)).collect();
        order.sort_unstable();
        let (mut open, mut misoriented) = (None, None);
        for group in order.chunk_by(|x, y| x.0 == y.0) {
            let h = group[0].1;
            let (a, b) = (self.origin[h as usize], self.target(h));
            match group {
                [_] => {
                    open.get_or_insert(SolidError::OpenSurface {
                        a,
                        b,
                        polygon: self.polygon[h as usize],
                    });
                }
                [_, (_, g)] if self.origin[*g as usize] == a => {
                    misoriented.get_or_insert(SolidError::InconsistentOrientation {
                        a,
                        b,
                        polygons: [self.polygon[h as usize], self.polygon[*g as usize]],
                    });
                }
                [_, (_, g)] => {
                    self.twin[h as usize] = *g;
                    self.twin[*g as usize] = h;
                }
                _ => {
                    let mut polygons: Vec<u32> = group
                        .iter()
                        .map(|&(_, h)| self.polygon[h as usize])
                        .collect();
                    polygons.sort_unstable();
                    return Err(SolidError::NonManifoldEdge {
                        a: a.min(b),
                        b: a.max(b),
                        polygons,
                    });
                }
            }
        }
        match open.or(misoriented) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Fails on the lowest vertex whose polygons form more than one fan
    /// (two solids touching at a point). Needs all twins linked.
    fn check_vertex_fans(&self, vertex_count: usize) -> Result<(), SolidError> {
        let mut fans = vec![0usize; vertex_count];
        let mut seen = vec![false; self.len()];
        for start in 0..self.len() as u32 {
            if seen[start as usize] {
                continue;
            }
            fans[self.origin[start as usize] as usize] += 1;
            // `rotate` permutes the half-edges leaving a vertex: this cycle ends.
            let mut h = start;
            loop {
                seen[h as usize] = true;
                h = self.rotate(h);
                if h == start {
                    break;
                }
            }
        }
        match fans.iter().position(|&f| f > 1) {
            Some(v) => Err(SolidError::NonManifoldVertex {
                vertex: v as u32,
                fans: fans[v],
            }),
            None => Ok(()),
        }
    }

    /// The connected component (shell) of each polygon and the number of shells.
    pub fn shells(&self) -> (Vec<u32>, usize) {
        let polygon_count = self.polygon_start.len() - 1;
        let mut shell = vec![u32::MAX; polygon_count];
        let mut count = 0;
        let mut stack = Vec::new();
        for seed in 0..polygon_count {
            if shell[seed] != u32::MAX {
                continue;
            }
            shell[seed] = count as u32;
            stack.push(seed as u32);
            while let Some(p) = stack.pop() {
                for h in self.of_polygon(p) {
                    let q = self.polygon[self.twin[h as usize] as usize];
                    if shell[q as usize] == u32::MAX {
                        shell[q as usize] = count as u32;
                        stack.push(q);
                    }
                }
            }
            count += 1;
        }
        (shell, count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tetrahedron, outward.
    fn tetra() -> Vec<Vec<u32>> {
        vec![vec![0, 2, 1], vec![0, 1, 3], vec![1, 2, 3], vec![2, 0, 3]]
    }

    #[test]
    fn tetrahedron_links() {
        let he = HalfEdges::build(&tetra(), 4).unwrap();
        assert_eq!(he.len(), 12);
        for h in 0..12u32 {
            let t = he.twin[h as usize];
            assert_eq!(he.twin[t as usize], h);
            assert_eq!(he.origin[t as usize], he.target(h));
        }
        // Three half-edges leave each vertex, one rotation cycle each.
        let mut h = 0;
        for _ in 0..3 {
            h = he.rotate(h);
            assert_eq!(he.origin[h as usize], he.origin[0]);
        }
        assert_eq!(h, 0);
        assert_eq!(he.shells().1, 1);
    }

    #[test]
    fn topology_errors() {
        let mut open = tetra();
        open.pop();
        assert!(matches!(
            HalfEdges::build(&open, 4),
            Err(SolidError::OpenSurface { .. })
        ));

        let mut flipped = tetra();
        flipped[3].reverse();
        assert!(matches!(
            HalfEdges::build(&flipped, 4),
            Err(SolidError::InconsistentOrientation { .. })
        ));

        let mut fin = tetra();
        fin.push(vec![0, 1, 4]);
        fin.push(vec![1, 0, 4]);
        let e = HalfEdges::build(&fin, 5).err().unwrap();
        assert!(
            matches!(&e, SolidError::NonManifoldEdge { a: 0, b: 1, polygons } if polygons.len() == 4),
            "{e:?}"
        );

        // Two tetrahedra sharing only vertex 3.
        let mut two = tetra();
        two.extend(
            tetra()
                .iter()
                .map(|p| p.iter().map(|&v| if v == 3 { 3 } else { v + 4 }).collect()),
        );
        assert!(matches!(
            HalfEdges::build(&two, 7),
            Err(SolidError::NonManifoldVertex { vertex: 3, fans: 2 })
        ));
    }
}
