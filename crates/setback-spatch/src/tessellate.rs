//! Triangulating S-patches.
//!
//! **Sampling.** With `k` segments per side, the domain is covered by
//! concentric copies of the polygon: ring `q = 0..=k` is the polygon scaled
//! by `q / k` about its centre, with `q` points per side (ring 0 is the
//! centre alone), so `1 + m k (k+1) / 2` vertices. Consecutive rings are
//! joined by `2q - 1` triangles per side, `m k^2` triangles in all,
//! counter-clockwise in the domain. For the hexagon this is the regular
//! triangular grid; for every `m` the triangles away from the centre are
//! close to equilateral (the `m` around the centre have an apex angle
//! `2 pi / m`).
//!
//! **Seams.** Ring `k` is the boundary: the vertex at `t = j / k` of side
//! `s` is exactly `DomainPolygon::side_point(s, j as f64 / k as f64)`, the
//! same expression a neighbour uses, and each corner is one vertex (the
//! `t = 0` point of side `s`, which is `corner(s)` exactly, is also the
//! `t = 1` end of side `s - 1`). [`DomainSampling::boundary`] lists, per side,
//! the `k + 1` vertex ids at `t = 0, 1/k, .., 1`.
//!
//! **Two evaluation paths.** [`tessellate_with`] evaluates one patch with
//! exact first partials at every sample ([`RationalSPatch::jets`]).
//! [`BasisTable`] tabulates the basis functions and their derivatives at the
//! samples once, and then evaluates any number of patches over the same
//! domain and depth as one dense matrix product.

use crate::axis_rotation::AxisRotation;
use crate::basis::SPatchBasis;
use crate::domain::DomainPolygon;
use crate::spatch::RationalSPatch;
use glam::{DVec2, DVec3};

/// A triangulated sampling of a domain polygon, shared by every patch over it.
#[derive(Clone, Debug, PartialEq)]
pub struct DomainSampling {
    domain: DomainPolygon,
    segments: usize,
    points: Vec<DVec2>,
    triangles: Vec<[u32; 3]>,
    boundary: Vec<Vec<u32>>,
}

impl DomainSampling {
    /// The ring sampling of `domain` with `segments >= 1` segments per side.
    ///
    /// # Panics
    /// If `segments == 0` or the vertex count does not fit in `u32`.
    pub fn new(domain: &DomainPolygon, segments: usize) -> Self {
        assert!(segments >= 1, "at least one segment per side");
        let m = domain.sides();
        let k = segments;
        let count = 1 + m * k * (k + 1) / 2;
        assert!(count <= u32::MAX as usize, "too many samples");
        let centre = domain.centre();
        // Ring q starts at 1 + m q (q-1) / 2; vertex (s, j), 0 <= j < q, at s q + j.
        let start = |q: usize| 1 + m * q * (q - 1) / 2;
        let id = |q: usize, s: usize, j: usize| -> u32 {
            if q == 0 {
                0
            } else if j == q {
                (start(q) + ((s + 1) % m) * q) as u32
            } else {
                (start(q) + s * q + j) as u32
            }
        };
        let mut points = Vec::with_capacity(count);
        points.push(centre);
        for q in 1..=k {
            for s in 0..m {
                for j in 0..q {
                    points.push(if q == k {
                        domain.side_point(s, j as f64 / k as f64)
                    } else {
                        centre
                            + (domain.side_point(s, j as f64 / q as f64) - centre)
                                * (q as f64 / k as f64)
                    });
                }
            }
        }
        let mut triangles = Vec::with_capacity(m * k * k);
        for q in 1..=k {
            for s in 0..m {
                for j in 0..q {
                    triangles.push([id(q, s, j), id(q, s, j + 1), id(q - 1, s, j)]);
                    if j + 1 < q {
                        triangles.push([id(q - 1, s, j), id(q, s, j + 1), id(q - 1, s, j + 1)]);
                    }
                }
            }
        }
        let boundary = (0..m)
            .map(|s| (0..=k).map(|j| id(k, s, j)).collect())
            .collect();
        DomainSampling {
            domain: domain.clone(),
            segments,
            points,
            triangles,
            boundary,
        }
    }

    /// The ring sampling with `inner` segments per side, whose boundary
    /// ring is replaced by `sides[s] + 1` points at `t = j / sides[s]` on
    /// each side `s`, joined to the next ring in by a strip (each step
    /// advancing on the ring or on the side, whichever's next midpoint comes
    /// first). With every count equal to `inner` this is [`Self::new`].
    ///
    /// # Panics
    /// If `inner == 0`, a side count is 0, or `sides.len()` is not the
    /// number of sides.
    pub fn with_side_counts(domain: &DomainPolygon, inner: usize, sides: &[usize]) -> Self {
        let m = domain.sides();
        assert_eq!(sides.len(), m, "one count per side");
        assert!(
            sides.iter().all(|&n| n >= 1),
            "at least one segment per side"
        );
        let k = inner;
        let ring = DomainSampling::new(domain, k);
        if sides.iter().all(|&n| n == k) {
            return ring;
        }
        // Rings 0..k-1 as they are (ring q starts at 1 + m q (q-1) / 2).
        let start = |q: usize| 1 + m * q * q.saturating_sub(1) / 2;
        let kept = start(k);
        let mut points = ring.points[..kept].to_vec();
        let mut triangles: Vec<[u32; 3]> = ring
            .triangles
            .iter()
            .filter(|t| t.iter().all(|&i| (i as usize) < kept))
            .copied()
            .collect();
        // Ring k - 1, per side: its points from corner s to corner s + 1.
        let q = k - 1;
        let inner_side = |s: usize| -> Vec<u32> {
            if q == 0 {
                return vec![0];
            }
            (0..=q)
                .map(|j| {
                    if j == q {
                        (start(q) + ((s + 1) % m) * q) as u32
                    } else {
                        (start(q) + s * q + j) as u32
                    }
                })
                .collect()
        };
        // The new boundary: corner s, then side s's points.
        let mut first = Vec::with_capacity(m);
        for (s, &n) in sides.iter().enumerate() {
            first.push(points.len() as u32);
            for j in 0..n {
                points.push(domain.side_point(s, j as f64 / n as f64));
            }
        }
        let boundary: Vec<Vec<u32>> = (0..m)
            .map(|s| {
                let mut ids: Vec<u32> = (0..sides[s] as u32).map(|j| first[s] + j).collect();
                ids.push(first[(s + 1) % m]);
                ids
            })
            .collect();
        for (s, outer) in boundary.iter().enumerate() {
            let inn = inner_side(s);
            let (n, l) = (outer.len() - 1, inn.len() - 1);
            let (mut i, mut j) = (0, 0);
            while i < n || j < l {
                let advance_outer = if j >= l {
                    true
                } else if i >= n {
                    false
                } else {
                    (i as f64 + 0.5) / n as f64 <= (j as f64 + 0.5) / l as f64
                };
                if advance_outer {
                    triangles.push([outer[i], outer[i + 1], inn[j]]);
                    i += 1;
                } else {
                    triangles.push([inn[j], outer[i], inn[j + 1]]);
                    j += 1;
                }
            }
        }
        DomainSampling {
            domain: domain.clone(),
            segments: k,
            points,
            triangles,
            boundary,
        }
    }

    /// The domain polygon.
    pub fn domain(&self) -> &DomainPolygon {
        &self.domain
    }

    /// Number of sides `m`.
    pub fn sides(&self) -> usize {
        self.domain.sides()
    }

    /// Segments per side `k` (of the interior rings, see [`Self::with_side_counts`]).
    pub fn segments(&self) -> usize {
        self.segments
    }

    /// Number of sample points, `1 + m k (k+1) / 2` for [`Self::new`].
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Never true (the centre is always a sample).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The sample points in the domain.
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// The triangles, counter-clockwise in the domain, `m k^2` of them for [`Self::new`].
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Per side `s`, the ids of the vertices at `t = j / n`, `j = 0..=n`
    /// (`n = k` for [`Self::new`], the side's count for [`Self::with_side_counts`]).
    pub fn boundary(&self) -> &[Vec<u32>] {
        &self.boundary
    }

    /// The vertex id of corner `c` (mod m).
    pub fn corner_vertex(&self, c: usize) -> u32 {
        self.boundary[c % self.sides()][0]
    }

    /// A tessellation from per-sample positions and normals.
    ///
    /// # Panics
    /// If the lengths differ from [`Self::len`].
    pub fn with_values(&self, positions: Vec<DVec3>, normals: Vec<DVec3>) -> PatchTessellation {
        assert!(positions.len() == self.len() && normals.len() == self.len());
        PatchTessellation {
            domain_points: self.points.clone(),
            positions,
            normals,
            triangles: self.triangles.clone(),
            boundary: self.boundary.clone(),
        }
    }
}

/// A triangle mesh of one patch.
#[derive(Clone, Debug, PartialEq)]
pub struct PatchTessellation {
    /// The sample points in the domain.
    pub domain_points: Vec<DVec2>,
    /// The surface points.
    pub positions: Vec<DVec3>,
    /// Unit normals `S_x x S_y / |S_x x S_y|` from the exact partials (NaN
    /// where the patch is singular).
    pub normals: Vec<DVec3>,
    /// Triangles, counter-clockwise in the domain.
    pub triangles: Vec<[u32; 3]>,
    /// Per side `k`, the vertex ids at `t = 0, 1/k, .., 1` (`k + 1` ids).
    pub boundary: Vec<Vec<u32>>,
}

impl PatchTessellation {
    /// The same tessellation turned by `rotation` and moved by `by`: the
    /// tessellation of a patch [`RationalSPatch::moved`] so, but for the
    /// rounding of its points (the normals turned; the domain points,
    /// triangles and sides kept).
    pub fn moved(&self, rotation: AxisRotation, by: DVec3) -> Self {
        PatchTessellation {
            domain_points: self.domain_points.clone(),
            positions: (self.positions.iter())
                .map(|&p| rotation.apply(p) + by)
                .collect(),
            normals: self.normals.iter().map(|&n| rotation.apply(n)).collect(),
            triangles: self.triangles.clone(),
            boundary: self.boundary.clone(),
        }
    }
}

/// Tessellates `patch` with `segments` per side (single-patch path).
pub fn tessellate(patch: &RationalSPatch, segments: usize) -> PatchTessellation {
    tessellate_with(patch, &DomainSampling::new(patch.domain(), segments))
}

/// Tessellates `patch` at a given sampling: the point and exact first
/// partials at every sample ([`RationalSPatch::jets`], the batched form of
/// [`RationalSPatch::jet`]), the normal from their cross product.
///
/// # Panics
/// If the sampling is of another domain.
pub fn tessellate_with(patch: &RationalSPatch, sampling: &DomainSampling) -> PatchTessellation {
    assert_eq!(
        patch.domain(),
        sampling.domain(),
        "the sampling is of another domain"
    );
    let jets = patch.jets(sampling.points());
    let positions = jets.iter().map(|j| j.point).collect();
    let normals = jets.iter().map(|j| j.normal()).collect();
    sampling.with_values(positions, normals)
}

/// Samples per block of the batch product (3 rows each): the block of the
/// result stays in the L2 cache.
const BLOCK: usize = 64;

/// The basis of S-patches of one domain and depth at a sampling, with its
/// first derivatives, for evaluating many patches as one matrix product.
///
/// With `S` samples and `K = C(n+m-1, m-1)` basis functions the table `A` is
/// `3S x K`, rows `3s, 3s+1, 3s+2` = `B_i(p_s)`, `dB_i/dx (p_s)`,
/// `dB_i/dy (p_s)` (the basis without the weights: `n!/i! l^i`). Stacking the
/// homogeneous control points of `P` patches as the columns of `C` (`K x 4P`,
/// column `4p + c` = component `c` of `[w b, w]`), `A C` holds every patch's
/// homogeneous point `H` and its partials `H_x`, `H_y` at every sample, from
/// which `S = H.xyz / H.w`, `S_x = (H_x.xyz H.w - H.xyz H_x.w) / H.w^2`, and
/// the normal `S_x x S_y` normalised.
///
/// **Floating-point operations** per call: `2 * 3S * K * 4P` in the product
/// (the `matrixmultiply` crate's `dgemm`, which picks AVX-512, AVX2+FMA or
/// SSE2 kernels at run time), plus about 45 per sample and patch to project.
#[derive(Clone, Debug, PartialEq)]
pub struct BasisTable {
    sampling: DomainSampling,
    depth: usize,
    count: usize,
    table: Vec<f64>,
}

impl BasisTable {
    /// Tabulates the basis of `sides`-sided patches of `depth` at `sampling`.
    ///
    /// # Panics
    /// If `sides != sampling.sides()` or `depth == 0`.
    pub fn new(sampling: &DomainSampling, sides: usize, depth: usize) -> Self {
        assert_eq!(
            sides,
            sampling.sides(),
            "the sampling has {} sides",
            sampling.sides()
        );
        let basis = SPatchBasis::new(sampling.domain().clone(), depth);
        let count = basis.len();
        let mut table = vec![0.0; 3 * sampling.len() * count];
        for (s, &p) in sampling.points().iter().enumerate() {
            let rows = &mut table[3 * s * count..3 * (s + 1) * count];
            let (v, rest) = rows.split_at_mut(count);
            let (dx, dy) = rest.split_at_mut(count);
            basis.eval_with_gradient_into(p, v, dx, dy);
        }
        BasisTable {
            sampling: sampling.clone(),
            depth,
            count,
            table,
        }
    }

    /// The sampling.
    pub fn sampling(&self) -> &DomainSampling {
        &self.sampling
    }

    /// The depth n.
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Number of basis functions `K`.
    pub fn basis_len(&self) -> usize {
        self.count
    }

    /// The row-major `3S x K` table (see the type's docs).
    pub fn table(&self) -> &[f64] {
        &self.table
    }

    /// The floating-point operations of the matrix product for `patches`
    /// patches: `2 * 3S * K * 4P`.
    pub fn product_flops(&self, patches: usize) -> f64 {
        2.0 * (3 * self.sampling.len()) as f64 * self.count as f64 * (4 * patches) as f64
    }

    /// Positions and unit normals of every patch at every sample into the
    /// buffers, patch-major: sample `s` of `patches[p]` at `p * S + s`.
    ///
    /// # Panics
    /// If a patch has another domain or depth, or a buffer is not `P * S` long.
    pub fn evaluate_into(
        &self,
        patches: &[&RationalSPatch],
        positions: &mut [DVec3],
        normals: &mut [DVec3],
    ) {
        let samples = self.sampling.len();
        let np = patches.len();
        assert!(positions.len() == np * samples && normals.len() == np * samples);
        if np == 0 {
            return;
        }
        let k = self.count;
        let cols = 4 * np;
        let mut control = vec![0.0; k * cols];
        for (p, patch) in patches.iter().enumerate() {
            assert!(
                patch.depth() == self.depth && patch.domain() == self.sampling.domain(),
                "patch {p} is not over this table's domain and depth"
            );
            for (r, h) in patch.control().iter().enumerate() {
                control[r * cols + 4 * p..r * cols + 4 * p + 4].copy_from_slice(&h.to_array());
            }
        }
        let mut product = vec![0.0; 3 * BLOCK * cols];
        for first in (0..samples).step_by(BLOCK) {
            let rows = (samples - first).min(BLOCK);
            let a = &self.table[3 * first * k..3 * (first + rows) * k];
            let c = &mut product[..3 * rows * cols];
            // SAFETY: a is (3 rows x k) row-major, control (k x cols) row-major,
            // c (3 rows x cols) row-major; the slices have exactly those sizes.
            unsafe {
                matrixmultiply::dgemm(
                    3 * rows,
                    k,
                    cols,
                    1.0,
                    a.as_ptr(),
                    k as isize,
                    1,
                    control.as_ptr(),
                    cols as isize,
                    1,
                    0.0,
                    c.as_mut_ptr(),
                    cols as isize,
                    1,
                );
            }
            for s in 0..rows {
                let h = &c[3 * s * cols..3 * (s + 1) * cols];
                let (hv, rest) = h.split_at(cols);
                let (hx, hy) = rest.split_at(cols);
                for p in 0..np {
                    let q = 4 * p;
                    let inv = 1.0 / hv[q + 3];
                    let pos = DVec3::new(hv[q], hv[q + 1], hv[q + 2]) * inv;
                    let sx = (DVec3::new(hx[q], hx[q + 1], hx[q + 2]) - pos * hx[q + 3]) * inv;
                    let sy = (DVec3::new(hy[q], hy[q + 1], hy[q + 2]) - pos * hy[q + 3]) * inv;
                    let out = p * samples + first + s;
                    positions[out] = pos;
                    normals[out] = sx.cross(sy).normalize();
                }
            }
        }
    }

    /// Tessellations of every patch (see [`Self::evaluate_into`]).
    pub fn evaluate(&self, patches: &[&RationalSPatch]) -> Vec<PatchTessellation> {
        let samples = self.sampling.len();
        let mut positions = vec![DVec3::ZERO; samples * patches.len()];
        let mut normals = vec![DVec3::ZERO; samples * patches.len()];
        self.evaluate_into(patches, &mut positions, &mut normals);
        positions
            .chunks_exact(samples.max(1))
            .zip(normals.chunks_exact(samples.max(1)))
            .map(|(p, n)| self.sampling.with_values(p.to_vec(), n.to_vec()))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{net_size, random_domain, random_patch, TestRng};
    use std::collections::HashMap;

    fn area(a: DVec2, b: DVec2, c: DVec2) -> f64 {
        0.5 * (b - a).perp_dot(c - a)
    }

    #[test]
    fn sampling_is_a_ccw_triangulated_disk_with_exact_seams() {
        let mut rng = TestRng::new(20);
        for m in [3, 4, 5, 6, 7, 8, 12, 20] {
            for k in 1..=7 {
                let domain = if k % 2 == 0 {
                    DomainPolygon::regular(m).unwrap()
                } else {
                    random_domain(m, &mut rng)
                };
                let s = DomainSampling::new(&domain, k);
                assert_eq!(s.len(), 1 + m * k * (k + 1) / 2);
                assert_eq!(s.triangles().len(), m * k * k);
                let pts = s.points();
                let total: f64 = s
                    .triangles()
                    .iter()
                    .map(|t| area(pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]))
                    .sum();
                let polygon: f64 = (0..m)
                    .map(|j| area(domain.centre(), domain.corner(j), domain.corner(j + 1)))
                    .sum();
                assert!(
                    (total - polygon).abs() < 1e-12 * polygon,
                    "m {m} k {k}: areas {total} vs {polygon}"
                );
                let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
                for t in s.triangles() {
                    let a = area(pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]);
                    assert!(a > 0.0, "m {m} k {k}: triangle {t:?} not counter-clockwise");
                    for e in 0..3 {
                        let (u, v) = (t[e], t[(e + 1) % 3]);
                        *edges.entry((u.min(v), u.max(v))).or_default() += 1;
                        // Every directed edge once (consistent orientation).
                    }
                }
                assert!(edges.values().all(|&c| c <= 2));
                // Euler characteristic of a disk.
                assert_eq!(
                    s.len() as i64 - edges.len() as i64 + s.triangles().len() as i64,
                    1
                );
                // The boundary edges are exactly the sides' polylines.
                let mut boundary_edges: Vec<(u32, u32)> = edges
                    .iter()
                    .filter(|(_, &c)| c == 1)
                    .map(|(&e, _)| e)
                    .collect();
                boundary_edges.sort_unstable();
                let mut expected: Vec<(u32, u32)> = s
                    .boundary()
                    .iter()
                    .flat_map(|b| b.windows(2).map(|w| (w[0].min(w[1]), w[0].max(w[1]))))
                    .collect();
                expected.sort_unstable();
                assert_eq!(boundary_edges, expected);
                for side in 0..m {
                    let b = &s.boundary()[side];
                    assert_eq!(b.len(), k + 1);
                    assert_eq!(b[k], s.boundary()[(side + 1) % m][0], "corners are shared");
                    assert_eq!(pts[s.corner_vertex(side) as usize], domain.corner(side));
                    for (j, &id) in b.iter().enumerate() {
                        // Bit for bit what a neighbour computes.
                        assert_eq!(
                            pts[id as usize],
                            domain.side_point(side, j as f64 / k as f64)
                        );
                    }
                }
                if m == 6 && k >= 2 {
                    // The regular hexagon gives equilateral triangles.
                    for t in s.triangles() {
                        let (a, b, c) =
                            (pts[t[0] as usize], pts[t[1] as usize], pts[t[2] as usize]);
                        let l = [(b - a).length(), (c - b).length(), (a - c).length()];
                        let ratio = l.iter().cloned().fold(0.0, f64::max)
                            / l.iter().cloned().fold(f64::MAX, f64::min);
                        if k % 2 == 0 {
                            assert!(ratio < 1.0 + 1e-9, "aspect {ratio}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn batch_table_matches_the_single_patch_path() {
        let mut rng = TestRng::new(21);
        for (m, depth, k) in [
            (3, 3, 5),
            (4, 2, 4),
            (6, 3, 6),
            (7, 4, 3),
            (12, 3, 4),
            (5, 5, 3),
        ] {
            let domain = random_domain(m, &mut rng);
            let sampling = DomainSampling::new(&domain, k);
            let table = BasisTable::new(&sampling, m, depth);
            // More patches than a block of columns, and more samples than a block of rows in some cases.
            let patches: Vec<RationalSPatch> = (0..9)
                .map(|_| random_patch(domain.clone(), depth, &mut rng))
                .collect();
            let refs: Vec<&RationalSPatch> = patches.iter().collect();
            let batch = table.evaluate(&refs);
            for (patch, tess) in patches.iter().zip(&batch) {
                let single = tessellate_with(patch, &sampling);
                assert_eq!(single.triangles, tess.triangles);
                assert_eq!(single.boundary, tess.boundary);
                assert_eq!(single.domain_points, tess.domain_points);
                let size = net_size(patch);
                for j in 0..sampling.len() {
                    let e = (single.positions[j] - tess.positions[j]).length();
                    assert!(e < 1e-13 * size, "m {m} n {depth}: position off by {e:e}");
                    let e = (single.normals[j] - tess.normals[j]).length();
                    assert!(e < 1e-10, "m {m} n {depth}: normal off by {e:e}");
                    assert!((single.normals[j].length() - 1.0).abs() < 1e-14);
                }
                // The boundary vertices lie on the boundary curves.
                for (side, ids) in tess.boundary.iter().enumerate() {
                    let curve = patch.boundary_curve(side);
                    for (j, &id) in ids.iter().enumerate() {
                        let e = (tess.positions[id as usize] - curve.point(j as f64 / k as f64))
                            .length();
                        assert!(e < 1e-13 * size, "boundary off by {e:e}");
                    }
                }
            }
        }
        let domain = DomainPolygon::regular(6).unwrap();
        let s = DomainSampling::new(&domain, 200);
        assert!(s.len() > 3 * BLOCK);
        let patch = random_patch(domain.clone(), 3, &mut rng);
        let table = BasisTable::new(&s, 6, 3);
        let t = &table.evaluate(&[&patch])[0];
        for j in (0..s.len()).step_by(97) {
            assert!(
                (t.positions[j] - patch.point(s.points()[j])).length() < 1e-13 * net_size(&patch)
            );
        }
        assert_eq!(
            table.product_flops(2),
            2.0 * 3.0 * s.len() as f64 * 56.0 * 8.0
        );
        assert_eq!(tessellate(&patch, 3).positions.len(), 1 + 6 * 6);
    }
}
