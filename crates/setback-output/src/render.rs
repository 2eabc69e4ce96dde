//! Software rendering of meshes to pictures, without a GPU.
//!
//! [`render`] draws a mesh with an orthographic camera fitted to its bounding
//! sphere, a z-buffer, per-pixel normals interpolated from the vertex normals,
//! and supersampled anti-aliasing. Patches are coloured by kind with
//! [`kind_colour`]; back faces get a darker tint so that inside-out patches show.
//!
//! With [`ZebraOptions`] the surface shows reflection lines instead: the
//! environment is a sphere at infinity painted with bands of latitude about a
//! fixed axis, and each pixel shows the band its reflected view ray hits. The
//! stripes depend on the normal only, so they run continuously over a G1 seam
//! but kink there, and stay smooth over a G2 one (the usual CAD check).
//!
//! The work happens in three passes over a supersampled frame: rasterise every
//! triangle into a depth and triangle-id buffer, shade every covered sample
//! (the deferred pass recomputes barycentrics), draw the overlay lines with a
//! depth test, then box-filter down in linear light.

use crate::colour::{kind_colour, linear_to_srgb, srgb_to_linear};
use crate::image::Image;
use crate::mesh::{Mesh, PatchKind};
use glam::DVec3;
use std::collections::HashMap;

/// Largest supersampling factor [`render`] uses; larger requests are clamped.
pub const MAX_SUPERSAMPLE: u32 = 8;

/// Reflection-line ("zebra") shading.
#[derive(Clone, Debug, PartialEq)]
pub struct ZebraOptions {
    /// Number of dark bands between the two poles of the environment sphere.
    pub stripes: u32,
    /// Axis of the environment's bands (world coordinates; need not be unit).
    pub direction: DVec3,
}

impl Default for ZebraOptions {
    /// Twelve bands of latitude about +Z.
    fn default() -> Self {
        ZebraOptions {
            stripes: 12,
            direction: DVec3::Z,
        }
    }
}

/// How [`render`] draws a mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// Samples per pixel along each axis (1 = no anti-aliasing), clamped to
    /// `1..=`[`MAX_SUPERSAMPLE`].
    pub supersample: u32,
    /// Direction from the mesh centre towards the eye (world coordinates;
    /// need not be unit). The camera looks along its opposite at the centre.
    pub view_direction: DVec3,
    /// World direction that appears upwards in the picture (need not be
    /// perpendicular to `view_direction`).
    pub up: DVec3,
    /// Free border around the bounding sphere, as a fraction of the picture's
    /// smaller side.
    pub margin: f64,
    /// Reflection lines instead of plain shading.
    pub zebra: Option<ZebraOptions>,
    /// Background colour (sRGB).
    pub background: [u8; 3],
    /// Line segments drawn over the surface (e.g. a control net), hidden where
    /// the surface is in front of them by more than a small depth bias, with a
    /// dot at each endpoint. They count for framing.
    pub overlay_lines: Vec<[DVec3; 2]>,
    /// Colour of the overlay lines and dots (sRGB).
    pub overlay_colour: [u8; 3],
    /// Draw every triangle edge (wireframe over the shading).
    pub draw_edges: bool,
    /// Draw the seams between patches, and the mesh boundary, as dark lines.
    pub draw_seams: bool,
}

impl Default for RenderOptions {
    /// 1000×800, supersample 3, seen from `(1, -1.3, 0.9)` with +Z up, white background.
    fn default() -> Self {
        RenderOptions {
            width: 1000,
            height: 800,
            supersample: 3,
            view_direction: DVec3::new(1.0, -1.3, 0.9),
            up: DVec3::Z,
            margin: 0.05,
            zebra: None,
            background: [255, 255, 255],
            overlay_lines: Vec::new(),
            overlay_colour: [25, 40, 110],
            draw_edges: false,
            draw_seams: false,
        }
    }
}

/// Renders `mesh` to a picture. Never fails: an empty mesh (and no overlay)
/// gives the plain background; triangles with out-of-range indices or
/// non-finite corners are skipped; missing or zero vertex normals fall back to
/// the facet normal.
pub fn render(mesh: &Mesh, options: &RenderOptions) -> Image {
    let ss = options.supersample.clamp(1, MAX_SUPERSAMPLE);
    let (width, height) = (
        options.width as usize * ss as usize,
        options.height as usize * ss as usize,
    );
    let Some(camera) = Camera::fit(mesh, options, width, height) else {
        return Image::new(options.width, options.height, options.background);
    };

    let projected: Vec<DVec3> = mesh.positions.iter().map(|&p| camera.project(p)).collect();
    let mut frame = Frame::new(width, height);
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if let Some(corners) = corners(&projected, tri) {
            frame.rasterise(t as u32, corners);
        }
    }

    let shader = Shader::new(mesh, options, &camera, &projected, f64::from(ss));
    let srgb = SrgbTable::new();
    let mut samples: Vec<[u8; 3]> = frame
        .triangle
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            if t == NO_TRIANGLE {
                options.background
            } else {
                let (x, y) = (i % width, i / width);
                srgb.encode(shader.shade(t as usize, x as f64 + 0.5, y as f64 + 0.5))
            }
        })
        .collect();

    let overlay = Overlay {
        camera: &camera,
        frame: &frame,
        colour: options.overlay_colour,
        line_radius: 0.9 * f64::from(ss),
        dot_radius: 2.6 * f64::from(ss),
    };
    for line in &options.overlay_lines {
        overlay.draw_line(&mut samples, line);
    }

    downsample(&samples, options.width, options.height, ss as usize, &srgb)
}

/// An orthographic camera: screen `x` right and `y` down in (supersampled)
/// pixels, depth growing towards the eye in world units.
struct Camera {
    centre: DVec3,
    right: DVec3,
    up: DVec3,
    toward_eye: DVec3,
    /// Pixels per world unit.
    scale: f64,
    half_width: f64,
    half_height: f64,
    /// Bounding-sphere radius, world units.
    radius: f64,
}

impl Camera {
    /// Fits the bounding sphere of the mesh and overlay into the frame; `None`
    /// if there is nothing finite to look at.
    fn fit(mesh: &Mesh, options: &RenderOptions, width: usize, height: usize) -> Option<Camera> {
        let points: Vec<DVec3> = mesh
            .positions
            .iter()
            .chain(options.overlay_lines.iter().flatten())
            .copied()
            .filter(|p| p.is_finite())
            .collect();
        let first = *points.first()?;
        let (lo, hi) = points
            .iter()
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let centre = 0.5 * (lo + hi);
        let radius = points
            .iter()
            .map(|p| p.distance(centre))
            .fold(0.0, f64::max);
        let radius = if radius > 0.0 { radius } else { 1.0 };

        let toward_eye = options
            .view_direction
            .try_normalize()
            .unwrap_or(RenderOptions::default().view_direction.normalize());
        let right = [options.up, DVec3::Z, DVec3::Y, DVec3::X]
            .into_iter()
            .find_map(|up| {
                up.cross(toward_eye)
                    .try_normalize()
                    .filter(|r| r.is_finite())
            })
            .expect("some axis is not parallel to the view");
        let up = toward_eye.cross(right);

        let fill = (1.0 - 2.0 * options.margin.clamp(0.0, 0.45)) * width.min(height) as f64;
        Some(Camera {
            centre,
            right,
            up,
            toward_eye,
            scale: fill / (2.0 * radius),
            half_width: 0.5 * width as f64,
            half_height: 0.5 * height as f64,
            radius,
        })
    }

    fn project(&self, p: DVec3) -> DVec3 {
        let d = p - self.centre;
        DVec3::new(
            self.half_width + self.scale * d.dot(self.right),
            self.half_height - self.scale * d.dot(self.up),
            d.dot(self.toward_eye),
        )
    }
}

/// The projected corners of a triangle, if its indices are valid and the
/// corners finite.
fn corners(projected: &[DVec3], tri: &[u32; 3]) -> Option<[DVec3; 3]> {
    let p = |i: u32| projected.get(i as usize).copied().filter(|p| p.is_finite());
    Some([p(tri[0])?, p(tri[1])?, p(tri[2])?])
}

/// Twice the signed area of `(a, b, p)` in screen coordinates.
fn edge(a: DVec3, b: DVec3, px: f64, py: f64) -> f64 {
    (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)
}

/// Barycentric coordinates of the sample `(px, py)` in the projected triangle
/// and twice its signed screen area; `None` if the triangle is edge-on.
fn barycentric([a, b, c]: [DVec3; 3], px: f64, py: f64) -> Option<([f64; 3], f64)> {
    let area = edge(a, b, c.x, c.y);
    if area == 0.0 || !area.is_finite() {
        return None;
    }
    let weights = [edge(b, c, px, py), edge(c, a, px, py), edge(a, b, px, py)];
    Some((weights.map(|w| w / area), area))
}

const NO_TRIANGLE: u32 = u32::MAX;

/// The supersampled visibility buffer: nearest depth and triangle per sample.
struct Frame {
    width: usize,
    height: usize,
    depth: Vec<f32>,
    triangle: Vec<u32>,
}

impl Frame {
    fn new(width: usize, height: usize) -> Frame {
        Frame {
            width,
            height,
            depth: vec![f32::NEG_INFINITY; width * height],
            triangle: vec![NO_TRIANGLE; width * height],
        }
    }

    /// Z-buffers triangle `t` into every sample whose centre it covers.
    fn rasterise(&mut self, t: u32, [a, b, c]: [DVec3; 3]) {
        let area = edge(a, b, c.x, c.y);
        if area == 0.0 || !area.is_finite() {
            return; // edge-on
        }
        let (lo, hi) = (a.min(b).min(c), a.max(b).max(c));
        if hi.x < 0.5 || hi.y < 0.5 || lo.x > self.width as f64 || lo.y > self.height as f64 {
            return; // off screen
        }
        // Sample centres sit at half-integers: columns ceil(lo - ½) ..= floor(hi - ½).
        let range = |lo: f64, hi: f64, n: usize| {
            let first = (lo - 0.5).ceil().max(0.0);
            let last = (hi - 0.5).floor().min(n as f64 - 1.0);
            (first as usize)..=(last as usize)
        };
        let (xs, ys) = (
            range(lo.x, hi.x, self.width),
            range(lo.y, hi.y, self.height),
        );
        // Barycentrics are affine in the sample position: step them along each row.
        let inv_area = 1.0 / area;
        let (du_dx, dv_dx) = ((b.y - c.y) * inv_area, (c.y - a.y) * inv_area);
        for y in ys {
            let (px, py) = (*xs.start() as f64 + 0.5, y as f64 + 0.5);
            let mut u = edge(b, c, px, py) * inv_area;
            let mut v = edge(c, a, px, py) * inv_area;
            let mut entered = false;
            for x in xs.clone() {
                let w = 1.0 - u - v;
                if u >= 0.0 && v >= 0.0 && w >= 0.0 {
                    entered = true;
                    let z = (u * a.z + v * b.z + w * c.z) as f32;
                    let i = y * self.width + x;
                    if z > self.depth[i] {
                        self.depth[i] = z;
                        self.triangle[i] = t;
                    }
                } else if entered {
                    break; // a row crosses a triangle once
                }
                u += du_dx;
                v += dv_dx;
            }
        }
    }
}

/// Colour of the back side of a surface, relative to its front (linear).
const BACK_TINT: [f32; 3] = [0.40, 0.30, 0.50];
/// Wireframe line width, output pixels.
const EDGE_WIDTH: f64 = 0.8;
/// Seam line width, output pixels.
const SEAM_WIDTH: f64 = 1.6;

/// Per-sample lighting: everything [`Shader::shade`] needs, precomputed.
struct Shader<'a> {
    mesh: &'a Mesh,
    projected: &'a [DVec3],
    /// Per triangle, its kind's colour in linear light.
    base_colours: Vec<[f32; 3]>,
    /// Unit facet normal per triangle (towards the eye if degenerate).
    facets: Vec<DVec3>,
    /// Whether the vertex normals can be used (one per position).
    smooth: bool,
    /// Per triangle, whether the edge opposite each corner is a seam.
    seams: Option<Vec<[bool; 3]>>,
    edges: bool,
    zebra: Option<(u32, DVec3)>,
    toward_eye: DVec3,
    /// Key and fill light directions and intensities.
    lights: [(DVec3, f32); 2],
    /// Up in the picture: ambient light is brighter on normals facing it.
    sky: DVec3,
    /// Supersampling factor: output pixel size in samples.
    ss: f64,
}

impl<'a> Shader<'a> {
    fn new(
        mesh: &'a Mesh,
        options: &RenderOptions,
        camera: &Camera,
        projected: &'a [DVec3],
        ss: f64,
    ) -> Self {
        let linear = |kind| kind_colour(kind).map(srgb_to_linear);
        let mut base_colours = vec![linear(PatchKind::Face); mesh.triangles.len()];
        let mut group_of = vec![0; mesh.triangles.len()];
        for (index, g) in mesh.covering_groups().iter().enumerate() {
            base_colours[g.triangles.clone()].fill(linear(g.kind));
            group_of[g.triangles.clone()].fill(index);
        }
        // Lights are fixed to the camera, so every view is lit alike.
        let camera_dir = |x: f64, y: f64, z: f64| {
            (x * camera.right + y * camera.up + z * camera.toward_eye).normalize()
        };
        Shader {
            mesh,
            projected,
            base_colours,
            facets: (0..mesh.triangles.len())
                .map(|t| mesh.triangle_normal(t).unwrap_or(camera.toward_eye))
                .collect(),
            smooth: mesh.normals.len() == mesh.positions.len(),
            seams: options.draw_seams.then(|| seam_flags(mesh, &group_of)),
            edges: options.draw_edges,
            zebra: options.zebra.as_ref().map(|z| {
                let axis = z.direction.try_normalize().unwrap_or(DVec3::Z);
                (z.stripes.max(1), axis)
            }),
            toward_eye: camera.toward_eye,
            lights: [
                (camera_dir(-0.5, 0.7, 0.6), 0.80),
                (camera_dir(0.8, -0.2, 0.5), 0.28),
            ],
            sky: camera.up,
            ss,
        }
    }

    /// The linear colour of triangle `t` at sample centre `(px, py)`.
    fn shade(&self, t: usize, px: f64, py: f64) -> [f32; 3] {
        let tri = self.mesh.triangles[t];
        let screen = tri.map(|i| self.projected[i as usize]);
        let Some((b, area)) = barycentric(screen, px, py) else {
            return [0.0; 3];
        };
        let facet = self.facets[t];
        let front = facet.dot(self.toward_eye) >= 0.0;
        let interpolated = if self.smooth {
            let n = tri.map(|i| self.mesh.normals[i as usize]);
            (b[0] * n[0] + b[1] * n[1] + b[2] * n[2]).try_normalize()
        } else {
            None
        };
        let mut n = interpolated.unwrap_or(facet);
        let mut base = self.base_colours[t];
        if !front {
            n = -n;
            base = [0, 1, 2].map(|k| base[k] * BACK_TINT[k]);
        }

        let mut colour = match self.zebra {
            Some((stripes, axis)) => self.zebra_colour(n, base, stripes, axis),
            None => self.lit_colour(n, base),
        };

        if self.edges || self.seams.is_some() {
            colour = self.lines(t, screen, b, area, colour);
        }
        colour
    }

    /// Darkens `colour` near drawn edges: triangle edges and seams.
    fn lines(
        &self,
        t: usize,
        screen: [DVec3; 3],
        b: [f64; 3],
        area: f64,
        mut colour: [f32; 3],
    ) -> [f32; 3] {
        // Distance from the sample to the edge opposite corner k, in output pixels.
        let lengths = [1, 2, 0].map(|k| {
            screen[k]
                .truncate()
                .distance(screen[(k + 1) % 3].truncate())
        });
        let distance = |k: usize| b[k] * area.abs() / lengths[k] / self.ss;
        if self.edges && (0..3).any(|k| distance(k) < 0.5 * EDGE_WIDTH) {
            colour = mix(colour, [0.02; 3], 0.55);
        }
        if let Some(seams) = &self.seams {
            if (0..3).any(|k| seams[t][k] && distance(k) < 0.5 * SEAM_WIDTH) {
                colour = mix(colour, [0.005; 3], 0.85);
            }
        }
        colour
    }

    /// Key + fill Lambert lighting, a sky/ground ambient term and a Blinn-Phong highlight.
    fn lit_colour(&self, n: DVec3, base: [f32; 3]) -> [f32; 3] {
        let ambient = 0.12 + 0.10 * (0.5 + 0.5 * n.dot(self.sky)) as f32;
        let diffuse: f32 = self
            .lights
            .iter()
            .map(|(l, intensity)| intensity * n.dot(*l).max(0.0) as f32)
            .sum();
        let (key, key_intensity) = self.lights[0];
        let half = (key + self.toward_eye).normalize();
        let specular = 0.22 * key_intensity * (n.dot(half).max(0.0) as f32).powi(48);
        base.map(|c| c * (ambient + diffuse) + specular)
    }

    /// Black and white bands of the reflected view direction's latitude about `axis`.
    fn zebra_colour(&self, n: DVec3, base: [f32; 3], stripes: u32, axis: DVec3) -> [f32; 3] {
        let v = self.toward_eye;
        let reflected = 2.0 * n.dot(v) * n - v;
        let latitude = reflected.dot(axis).clamp(-1.0, 1.0).acos() / std::f64::consts::PI;
        let band = (latitude * f64::from(2 * stripes)).floor() as i64;
        let stripe = if band % 2 == 0 {
            mix([0.85; 3], base, 0.25)
        } else {
            [0.012; 3]
        };
        let shade = 0.65 + 0.35 * n.dot(v).max(0.0) as f32;
        stripe.map(|c| c * shade)
    }
}

fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    [0, 1, 2].map(|k| a[k] + (b[k] - a[k]) * t)
}

/// For each triangle, whether the edge opposite each corner lies between two
/// different groups or on the boundary.
fn seam_flags(mesh: &Mesh, group_of: &[usize]) -> Vec<[bool; 3]> {
    let edge_key = |tri: &[u32; 3], k: usize| {
        let (a, b) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
        (a.min(b), a.max(b))
    };
    // Per undirected edge: first group seen, use count, whether groups differ.
    let mut edges: HashMap<(u32, u32), (usize, u32, bool)> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let e = edges
                .entry(edge_key(tri, k))
                .or_insert((group_of[t], 0, false));
            e.1 += 1;
            e.2 |= e.0 != group_of[t];
        }
    }
    mesh.triangles
        .iter()
        .map(|tri| {
            [0, 1, 2].map(|k| {
                let (_, count, differs) = edges[&edge_key(tri, k)];
                differs || count == 1
            })
        })
        .collect()
}

/// Draws overlay line segments into the supersampled picture.
struct Overlay<'a> {
    camera: &'a Camera,
    frame: &'a Frame,
    colour: [u8; 3],
    line_radius: f64,
    dot_radius: f64,
}

impl Overlay<'_> {
    /// A segment as a row of discs one sample apart, and a dot at each end.
    fn draw_line(&self, samples: &mut [[u8; 3]], line: &[DVec3; 2]) {
        let [p, q] = line.map(|p| self.camera.project(p));
        if !p.is_finite() || !q.is_finite() {
            return;
        }
        let steps = p.truncate().distance(q.truncate()).ceil().min(1e6) as usize;
        for k in 0..=steps {
            let s = p.lerp(q, k as f64 / steps.max(1) as f64);
            self.disc(samples, s, self.line_radius);
        }
        self.disc(samples, p, self.dot_radius);
        self.disc(samples, q, self.dot_radius);
    }

    /// Fills the samples within `radius` of `centre` that the surface does not
    /// hide (with a depth bias of 1% of the bounding radius).
    fn disc(&self, samples: &mut [[u8; 3]], centre: DVec3, radius: f64) {
        let (w, h) = (self.frame.width as f64, self.frame.height as f64);
        if centre.x < -radius
            || centre.y < -radius
            || centre.x > w + radius
            || centre.y > h + radius
        {
            return;
        }
        let bias = (0.01 * self.camera.radius) as f32;
        let xs = (centre.x - radius).floor().max(0.0) as usize
            ..(centre.x + radius).ceil().min(w) as usize;
        let ys = (centre.y - radius).floor().max(0.0) as usize
            ..(centre.y + radius).ceil().min(h) as usize;
        for y in ys {
            for x in xs.clone() {
                let (dx, dy) = (x as f64 + 0.5 - centre.x, y as f64 + 0.5 - centre.y);
                let i = y * self.frame.width + x;
                if dx * dx + dy * dy <= radius * radius
                    && centre.z as f32 + bias >= self.frame.depth[i]
                {
                    samples[i] = self.colour;
                }
            }
        }
    }
}

/// sRGB encoding and decoding by table lookup.
struct SrgbTable {
    decode: [f32; 256],
    encode: Vec<u8>,
}

impl SrgbTable {
    const STEPS: usize = 4096;

    fn new() -> SrgbTable {
        SrgbTable {
            decode: std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0)),
            encode: (0..=Self::STEPS)
                .map(|i| (linear_to_srgb(i as f32 / Self::STEPS as f32) * 255.0).round() as u8)
                .collect(),
        }
    }

    fn encode(&self, linear: [f32; 3]) -> [u8; 3] {
        linear.map(|c| {
            let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
            self.encode[(c * Self::STEPS as f32).round() as usize]
        })
    }
}

/// Averages each `ss × ss` block of samples in linear light.
fn downsample(samples: &[[u8; 3]], width: u32, height: u32, ss: usize, srgb: &SrgbTable) -> Image {
    let sample_width = width as usize * ss;
    let weight = 1.0 / (ss * ss) as f32;
    let mut image = Image::new(width, height, [0; 3]);
    for y in 0..height as usize {
        for x in 0..width as usize {
            let mut sum = [0.0f32; 3];
            for sy in 0..ss {
                let row = (y * ss + sy) * sample_width + x * ss;
                for s in &samples[row..row + ss] {
                    for k in 0..3 {
                        sum[k] += srgb.decode[s[k] as usize];
                    }
                }
            }
            image.pixels[y * width as usize + x] = srgb.encode(sum.map(|c| c * weight));
        }
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    fn small(width: u32, height: u32) -> RenderOptions {
        RenderOptions {
            width,
            height,
            ..RenderOptions::default()
        }
    }

    #[test]
    fn sphere_is_centred_on_the_background() {
        let options = small(120, 90);
        let image = render(&shapes::sphere(8), &options);
        assert_eq!((image.width, image.height), (120, 90));
        for (x, y) in [(0, 0), (119, 0), (0, 89), (119, 89)] {
            assert_eq!(
                image.pixel(x, y),
                Some(options.background),
                "corner {x},{y}"
            );
        }
        let centre = image.pixel(60, 45).unwrap();
        assert_ne!(centre, options.background);
        // Lit from the upper left: the upper-left quadrant is brighter.
        let lum = |x, y| {
            image
                .pixel(x, y)
                .unwrap()
                .iter()
                .map(|&c| c as u32)
                .sum::<u32>()
        };
        assert!(lum(48, 33) > lum(72, 57));
    }

    #[test]
    fn png_of_a_render_decodes_to_the_same_pixels() {
        let image = render(&shapes::sphere(4), &small(33, 21));
        let mut bytes = Vec::new();
        image.write_png(&mut bytes).unwrap();
        let mut reader = png::Decoder::new(bytes.as_slice()).read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (33, 21));
        assert_eq!(buf, image.pixels.as_flattened());
    }

    #[test]
    fn kinds_have_their_colours() {
        // The cube's +Y face seen head-on (from +Y, Z up) fills the middle.
        let mut mesh = shapes::cube();
        for g in &mut mesh.groups {
            g.kind = PatchKind::VertexBlend;
        }
        let options = RenderOptions {
            view_direction: DVec3::Y,
            ..small(64, 64)
        };
        let [r, g, b] = render(&mesh, &options).pixel(32, 32).unwrap();
        assert!(r > g && r > b, "vertex blends are red: {r} {g} {b}");
    }

    #[test]
    fn inside_out_is_darker() {
        let mesh = shapes::sphere(6);
        let mut flipped = mesh.clone();
        for t in &mut flipped.triangles {
            t.swap(1, 2);
        }
        let options = small(60, 60);
        let lum = |m: &Mesh| {
            render(m, &options)
                .pixels
                .iter()
                .flatten()
                .map(|&c| c as u64)
                .sum::<u64>()
        };
        assert!(lum(&flipped) < lum(&mesh));
    }

    #[test]
    fn zebra_has_dark_and_light_stripes() {
        let options = RenderOptions {
            zebra: Some(ZebraOptions::default()),
            supersample: 2,
            ..small(160, 160)
        };
        let image = render(&shapes::sphere(24), &options);
        let lum: Vec<u32> = image
            .pixels
            .iter()
            .filter(|p| **p != options.background)
            .map(|p| p.iter().map(|&c| c as u32).sum())
            .collect();
        let dark = lum.iter().filter(|&&l| l < 3 * 40).count();
        let light = lum.iter().filter(|&&l| l > 3 * 160).count();
        assert!(
            dark > lum.len() / 8 && light > lum.len() / 8,
            "{dark} {light} of {}",
            lum.len()
        );
    }

    #[test]
    fn empty_mesh_and_degenerate_input() {
        let options = small(20, 10);
        let image = render(&Mesh::default(), &options);
        assert_eq!(image, Image::new(20, 10, options.background));
        // Garbage that must not panic: bad indices, NaN, missing normals, one point.
        let mut mesh = shapes::tetrahedron();
        mesh.triangles.push([0, 1, 99]);
        mesh.positions.push(DVec3::NAN);
        mesh.triangles.push([0, 1, 4]);
        mesh.normals.clear();
        render(&mesh, &options);
        let point = Mesh {
            positions: vec![DVec3::ONE],
            ..Mesh::default()
        };
        render(
            &point,
            &RenderOptions {
                supersample: 0,
                view_direction: DVec3::ZERO,
                ..options
            },
        );
    }

    #[test]
    fn overlay_lines_show_in_front_and_hide_behind() {
        let mesh = shapes::cube();
        let base = RenderOptions {
            view_direction: DVec3::Y,
            supersample: 1,
            background: [255, 255, 255],
            ..small(100, 100)
        };
        // A vertical line in front of the +Y face, and one behind the cube.
        let front = RenderOptions {
            overlay_lines: vec![[DVec3::new(0.0, 1.2, -0.5), DVec3::new(0.0, 1.2, 0.5)]],
            ..base.clone()
        };
        let behind = RenderOptions {
            overlay_lines: vec![[DVec3::new(0.0, -1.2, -0.5), DVec3::new(0.0, -1.2, 0.5)]],
            ..base.clone()
        };
        let image = render(&mesh, &front);
        assert_eq!(image.pixel(50, 50), Some(base.overlay_colour));
        assert_ne!(
            render(&mesh, &behind).pixel(50, 50),
            Some(base.overlay_colour)
        );
    }

    #[test]
    fn seams_and_edges_darken() {
        let mesh = shapes::sphere(6);
        let plain = small(100, 100);
        let lum = |o: &RenderOptions| {
            render(&mesh, o)
                .pixels
                .iter()
                .flatten()
                .map(|&c| c as u64)
                .sum::<u64>()
        };
        let seams = RenderOptions {
            draw_seams: true,
            ..plain.clone()
        };
        let edges = RenderOptions {
            draw_edges: true,
            ..plain.clone()
        };
        assert!(lum(&seams) < lum(&plain));
        assert!(lum(&edges) < lum(&seams));
    }
}
