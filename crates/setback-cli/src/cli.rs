//! The command line: every subcommand, flag and help text (clap derive).
//!
//! Numbers are checked here, before anything is computed, so that a bad
//! value is a usage error (exit 2) naming the flag.

use clap::{ArgMatches, Args, FromArgMatches, Parser, Subcommand};
use glam::DVec3;
use setback_blend::config::MIN_MU;
use std::path::PathBuf;

const MAIN_HELP: &str = "\
With no subcommand, `setback` runs `setback demo`.

Examples:
  setback                                    # the demo gallery in ./setback-demo/
  setback examples                           # the built-in vertices
  setback vertex --example suitcase -o suitcase.glb -o suitcase.png
  setback examples lbracket --spec > corner.json   # a vertex spec to edit
  setback vertex --spec corner.json --radius 0.5 -o blend.json -o blend.glb
  setback check blend.json                   # exit 1 if a seam misses its claim
  setback render blend.json -o blend.png --zebra
  setback sheet -e suitcase -e pyramid6 -o sheet.png
  setback round part.obj --radius 0.5 -o part.stl -o part.json
  setback round menger:2 --radius 0.1 -o menger.glb -o menger.png

Exit status: 0 ok, 1 a check failed, 2 bad input or usage, 3 infeasible
geometry, 4 cannot write an output file, 5 internal error (a bug).";

/// Round polyhedral vertices with exact G1 blends: circular edge blends and
/// one rational S-patch per vertex (Zhou & Qian 2010).
#[derive(Debug, Parser)]
#[command(name = "setback", version, after_help = MAIN_HELP)]
pub struct Cli {
    /// What to do (default: demo).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Blend every built-in example and round a few solids; write meshes,
    /// exact JSON, pictures, parameter-study sheets and a continuity report
    /// into a folder.
    Demo(Deferred<DemoArgs>),
    /// List the built-in example vertices, or show one (as a vertex spec with --spec).
    Examples(Deferred<ExamplesArgs>),
    /// Blend one vertex (a built-in example or a vertex spec file) and write it.
    Vertex(Deferred<VertexArgs>),
    /// Draw several vertex blends side by side with captions, into one PNG.
    Sheet(Deferred<SheetArgs>),
    /// Check the continuity claims of an exact-geometry JSON file, seam by seam.
    Check(Deferred<CheckArgs>),
    /// Draw an exact-geometry JSON file or a mesh file (.stl, .obj, .off) as PNG.
    Render(Deferred<RenderArgs>),
    /// Round every edge and vertex of a solid (a mesh file or a built-in
    /// shape) and write it.
    Round(Deferred<RoundArgs>),
}

/// A subcommand's arguments, built only when that subcommand runs or
/// shows its help (`clap::Command::defer`): every command line would
/// otherwise build the flags and help texts of all seven.
#[derive(Debug)]
pub struct Deferred<A>(pub A);

impl<A> std::ops::Deref for Deferred<A> {
    type Target = A;
    fn deref(&self) -> &A {
        &self.0
    }
}

impl<A: FromArgMatches> FromArgMatches for Deferred<A> {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        A::from_arg_matches(matches).map(Deferred)
    }
    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches(matches)
    }
}

impl<A: Args> Args for Deferred<A> {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        cmd.defer(A::augment_args)
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        cmd.defer(A::augment_args_for_update)
    }
}

const DEMO_HELP: &str = "\
Writes, for every example of `setback examples`:
  meshes/NAME.glb, NAME.obj, NAME.stl   triangle meshes with exact normals
  exact/NAME.json                       exact geometry (see `setback check`)
  pictures/NAME.png, NAME-zebra.png     shaded and reflection lines
and sheets/fig1.png, fig1-zebra.png, mu.png, fullness.png, concave.png (the
paper's Fig. 1 and its parameter studies), solids/ (an L-bracket, a level-1
Menger sponge and a three-beam corner rounded whole, as `setback round`
does: NAME.glb, .stl, .json, .png, -zebra.png) and report.txt (the
continuity report of every blend and the seam check of every solid).

Examples:
  setback demo
  setback demo --out /tmp/gallery --size 480x400";

const EXAMPLES_HELP: &str = "\
Examples:
  setback examples                      # one line per example
  setback examples lbracket             # its edges, faces and S-patch sides
  setback examples lbracket --spec > lbracket.json
  setback vertex --spec lbracket.json -o lbracket.glb";

const VERTEX_HELP: &str = "\
Output formats, by extension (give -o as often as you like):
  .json  exact geometry: S-patch, edge blends, face planes and seams
  .glb .gltf .obj .stl .ply   triangle mesh, normals from the exact surfaces
  .png   picture (--zebra, --net, --size, --view)
  .step .stp   exact B-rep (AP214): an open shell of the S-patch's exact
         rational pieces (fitted above --step-max-degree) and the edge blends
The files are written all or none (an existing file keeps its contents on
failure).

Overrides apply to every edge. --setback D sets every setback and run to D
(an error if too small for the radii). --radius R without --setback also
recomputes the setbacks: 1.5 times the larger of R and the least feasible one.

Prints the continuity summary on stdout: the largest gap and normal angle
over all seams, and whether the S-patch is regular (no pole, no fold).

Examples:
  setback vertex --example suitcase -o suitcase.glb -o suitcase.json
  setback vertex --example pyramid5 --radius 0.5 -o p5.png --zebra --size 800x600
  setback vertex --example lbracket --setback 2.5 --mu 0.25 -o l.obj --report
  setback vertex --spec corner.json -o corner.png --net";

const SHEET_HELP: &str = "\
Each picture is captioned with the example's name and summary (a spec's
file name). Examples come first, in the order given, then specs.

Examples:
  setback sheet -e suitcase-mu13 -e suitcase-mu78 -o mu.png
  setback sheet -e suitcase -e pyramid4 -e pyramid6 --zebra --columns 3 -o zebra.png
  setback sheet --spec a.json --spec b.json --size 480x400 -o specs.png";

const CHECK_HELP: &str = "\
Reads any file in the exact-geometry format (setback-geometry version 1),
samples every seam at N+1 parameters with exact derivatives, and prints a
table: seam, its two ends, the claim (G0 or G1), the largest gap and normal
angle, and whether the claim holds. A seam holds when its gap is at most
REL times the size of the model (the diagonal of the control points' box)
and, for G1, its angle at most RAD with the normals on the same side.

Exit status: 0 every seam holds, 1 some seam does not, 2 the file cannot be
read (missing, malformed JSON with line and column, wrong format or version,
an invalid patch or seam).

Examples:
  setback check blend.json
  setback check blend.json --json > report.json
  setback check other.json --samples 200 --angle-tol 1e-6 --gap-tol 1e-7";

const RENDER_HELP: &str = "\
Exact geometry: every S-patch and rational_bezier_rect is tessellated; planes
are drawn only if they carry a \"boundary\". Mesh files are drawn with facet
normals.

Examples:
  setback render blend.json -o blend.png
  setback render blend.json -o blend-zebra.png --zebra --size 1200x900
  setback render part.stl -o part.png";

/// The help text after `setback round --help`'s flags, with the built-in shapes.
fn round_help() -> String {
    let mut shapes = String::new();
    for (name, what) in setback_solid::shapes::NAMES {
        shapes.push_str(&format!("  {name:<17} {what}\n"));
    }
    format!(
        "\
MODEL is a mesh file (.obj, .off, .stl: a closed, oriented 2-manifold; several
shells and cavities are fine) or one of these built-in shapes:
{shapes}
Every edge gets a circular blend of radius R, every vertex one rational
S-patch, meeting the faces and each other with exact tangent-plane (G1)
continuity. The setback of an edge at a vertex (how far along the edge its
blend ends) is by default 1.5 times the larger of R and the least feasible
one (--setback-factor), shrunk where an edge is too short for both ends (a
note says where); --setback D is used as given or refused.

Output formats, by extension (give -o as often as you like):
  .json  exact geometry: every S-patch, edge blend, trimmed face and seam
  .glb .gltf .obj .stl .ply   closed triangle mesh, normals from the surfaces
  .png   picture (--zebra, --size, --view)
  .step .stp   exact B-rep (AP214): one closed solid per piece, every
         S-patch as exact rational pieces (fitted above --step-max-degree)
The files are made before the first one is written, and written all or
none (an existing file keeps its contents on failure); the seam check ends
beside them (a seam that misses its claim exits 1 with the files written).

--params FILE.json sets single edges' radius and mu and single setbacks
(used as given); an edge is its id (as messages print them) or its ends'
positions, a vertex its id or position:
  {{\"edges\": [{{\"edge\": 12, \"radius\": 0.25}}, {{\"edge\": [[0, 0, 0], [1, 0, 0]], \"mu\": 0.25}}],
   \"setbacks\": [{{\"vertex\": 3, \"edge\": 12, \"setback\": 0.4}}]}}

Prints the input's vertex, edge and face counts, the blends built, the
clamped setbacks, the mesh size, the seam check of the exact geometry (the
largest gap and normal angle over all seams, and the angle allowed: 1e-9
rad, or for models far from the origin 100 times the rounding floor
eps * extent / (smallest radius * min(flattest bend, 1)); skipped with
--no-check) and the files written. A progress bar shows on stderr when it
is a terminal (not with --quiet).

Exit status: 0 ok, 1 a seam misses its claim (when checked; the files are
still written), 2 bad input (unreadable or open mesh, bad flag or parameter
file), 3 infeasible geometry (the message names the vertex, edge or face and
the largest value that fits; also where two blends on one face would
overlap), 4 cannot write an output file, 5 a bug (the mesh built is not closed
and consistently oriented; nothing is written).

Examples:
  setback round part.obj --radius 1 -o part.stl
  setback round menger:2 --radius 0.1 -o menger.glb -o menger.json
  setback round lbracket --radius 0.1 --setback 0.2 --mu 0.25 -o l.png --zebra
  setback round part.stl --radius 0.5 --params edges.json -o part.obj --no-check
  setback check menger.json"
    )
}

/// `setback round`.
#[derive(Debug, Args)]
#[command(after_help = round_help(), allow_negative_numbers = true)]
pub struct RoundArgs {
    /// A mesh file (.obj, .off, .stl) or a built-in shape (see below).
    #[arg(value_name = "MODEL")]
    pub model: String,
    /// Radius of every edge blend (> 0).
    #[arg(long, short = 'r', value_name = "R", value_parser = parse_positive)]
    pub radius: f64,
    /// Setback of every edge at every vertex (> 0), used as given: an error
    /// where it is too small for the radius or does not fit its edge.
    #[arg(long, value_name = "D", value_parser = parse_positive, conflicts_with = "setback_factor")]
    pub setback: Option<f64>,
    /// Setbacks K times the larger of R and the least feasible one, shrunk
    /// where an edge is too short [default: 1.5].
    #[arg(long, value_name = "K", value_parser = parse_positive)]
    pub setback_factor: Option<f64>,
    /// The paper's mu on every edge, in [0.001, 1) [default: 1/3].
    #[arg(long, value_name = "MU", value_parser = parse_mu, help = mu_help("[default: 1/3]"))]
    pub mu: Option<f64>,
    /// The paper's lambda: S-patch free points at vertex + F * r * mean normal.
    #[arg(long, value_name = "F", value_parser = parse_finite, default_value_t = 0.0)]
    pub fullness: f64,
    /// Least straight run left on every edge, as a fraction of its length, in [0, 1).
    #[arg(long, value_name = "FRACTION", value_parser = parse_unit_interval, default_value_t = 0.02)]
    pub min_run: f64,
    /// Per-edge radii and mu, per-end setbacks (JSON, see below).
    #[arg(long, value_name = "FILE.json")]
    pub params: Option<PathBuf>,
    /// Input tolerance, a length: points closer than T are the same point and
    /// corners within T of a plane lie on it; faces are healed to exact
    /// planes moving no vertex farther [default: from the file: 4 times the
    /// float32 spacing at the largest coordinate, or the last written digit
    /// of text files, within 1e-9 to 1e-4 of the model's size].
    #[arg(long, value_name = "T", value_parser = parse_positive)]
    pub input_tolerance: Option<f64>,
    /// Chordal tolerance of the mesh, a length [default: 1% of the smallest radius].
    #[arg(long, value_name = "T", value_parser = parse_positive)]
    pub tolerance: Option<f64>,
    /// Mesh segments per S-patch side and across each edge blend (instead of
    /// deriving them from the tolerance).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=256))]
    pub segments: Option<u32>,
    /// Mesh quality: longest side of an edge blend triangle along the edge
    /// over its side across (> 0) [default: none, one segment along each
    /// straight half of an edge blend].
    #[arg(long, value_name = "A", value_parser = parse_positive)]
    pub max_aspect: Option<f64>,
    /// Mesh quality: add interior points to the flat faces where a
    /// triangle's smallest angle is below this, in degrees, in (0, 30]
    /// [default: none, faces triangulated from their boundary alone].
    #[arg(long, value_name = "DEG", value_parser = parse_face_angle)]
    pub face_min_angle: Option<f64>,
    /// Refuse a mesh estimated to take more triangles than this (> 0),
    /// before meshing [default: 1e8].
    #[arg(long, value_name = "N", value_parser = parse_positive)]
    pub max_triangles: Option<f64>,
    /// Check every S-patch for regularity (no pole, no fold); notes name the
    /// irregular ones.
    #[arg(long)]
    pub check_regularity: bool,
    /// Check every seam of the exact geometry (the default).
    #[arg(long, conflicts_with = "no_check")]
    pub check: bool,
    /// Do not check the seams.
    #[arg(long)]
    pub no_check: bool,
    /// Largest B-spline degree in STEP output: a vertex blend whose exact
    /// pieces are of higher degree (n (m - 2) for m sides) is fitted within it.
    #[arg(long, value_name = "N", default_value_t = setback_step::DEFAULT_MAX_DEGREE as u32, value_parser = clap::value_parser!(u32).range(2..=64))]
    pub step_max_degree: u32,
    /// Largest distance of a STEP piece fitted within --step-max-degree
    /// from the exact piece, as a fraction of the model's size.
    #[arg(long, value_name = "T", default_value_t = setback_step::DEFAULT_TOLERANCE)]
    pub step_tolerance: f64,
    /// Output file; the extension picks the format (repeat for several).
    #[arg(short, long = "output", value_name = "FILE", required = true)]
    pub outputs: Vec<PathBuf>,
    /// Reflection lines instead of plain shading (.png).
    #[arg(long)]
    pub zebra: bool,
    /// Direction from the object towards the eye (.png), e.g. 1,-1,0.5
    /// (need not be unit) [default: 1,-1.3,0.9].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_view, allow_hyphen_values = true)]
    pub view: Option<DVec3>,
    /// Picture size in pixels (.png).
    #[arg(long, value_name = "WxH", default_value = "800x640", value_parser = parse_size)]
    pub size: (u32, u32),
    /// No progress bar and no summary: only errors are printed.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Print the wall time of each stage (read, build, round, mesh,
    /// seam check, write) on stderr.
    #[arg(long)]
    pub timings: bool,
}

/// `setback demo`.
#[derive(Debug, Args)]
#[command(after_help = DEMO_HELP)]
pub struct DemoArgs {
    /// Folder to write into (created if missing).
    #[arg(long, value_name = "DIR", default_value = "setback-demo")]
    pub out: PathBuf,
    /// Size of each picture.
    #[arg(long, value_name = "WxH", default_value = "360x300", value_parser = parse_size)]
    pub size: (u32, u32),
}

impl Default for DemoArgs {
    fn default() -> Self {
        DemoArgs {
            out: PathBuf::from("setback-demo"),
            size: (360, 300),
        }
    }
}

/// `setback examples`.
#[derive(Debug, Args)]
#[command(after_help = EXAMPLES_HELP)]
pub struct ExamplesArgs {
    /// Show this example in detail.
    pub name: Option<String>,
    /// Print the example as a vertex spec (JSON), to edit and use with `vertex --spec`.
    #[arg(long, requires = "name")]
    pub spec: bool,
}

/// Where a vertex comes from: `--example NAME` or `--spec FILE`.
#[derive(Debug, Args)]
#[group(required = true, multiple = false)]
pub struct VertexSource {
    /// A built-in example (see `setback examples`).
    #[arg(long, short = 'e', value_name = "NAME")]
    pub example: Option<String>,
    /// A vertex spec file (JSON; see docs/vertex-spec.md).
    #[arg(long, value_name = "FILE.json")]
    pub spec: Option<PathBuf>,
}

/// Changes to the vertex, applied to every edge.
#[derive(Debug, Clone, Default, Args)]
pub struct Overrides {
    /// Radius of every edge blend (> 0); recomputes the setbacks unless --setback is given.
    #[arg(long, value_name = "R", value_parser = parse_positive)]
    pub radius: Option<f64>,
    /// Setback (and run) of every edge (> 0), used as given.
    #[arg(long, value_name = "D", value_parser = parse_positive)]
    pub setback: Option<f64>,
    /// The paper's mu on every edge, in [0.001, 1).
    #[arg(long, value_name = "MU", value_parser = parse_mu, help = mu_help(""))]
    pub mu: Option<f64>,
    /// The paper's lambda: free control points at vertex + F * mean normal.
    #[arg(long, value_name = "F", value_parser = parse_finite)]
    pub fullness: Option<f64>,
}

/// How pictures look.
#[derive(Debug, Clone, Args)]
pub struct PictureArgs {
    /// Reflection lines instead of plain shading.
    #[arg(long)]
    pub zebra: bool,
    /// Draw the S-patch control net over the surface.
    #[arg(long)]
    pub net: bool,
    /// Direction from the object towards the eye, e.g. 1,-1,0.5 (need not
    /// be unit) [default: along the vertex's mean face normal, tilted 30
    /// degrees].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_view, allow_hyphen_values = true)]
    pub view: Option<DVec3>,
}

/// `setback vertex`.
#[derive(Debug, Args)]
#[command(after_help = VERTEX_HELP, allow_negative_numbers = true)]
pub struct VertexArgs {
    #[command(flatten)]
    pub source: VertexSource,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Output file; the extension picks the format (repeat for several).
    #[arg(short, long = "output", value_name = "FILE", required = true)]
    pub outputs: Vec<PathBuf>,
    /// Largest B-spline degree in STEP output: a blend whose exact pieces
    /// are of higher degree (n (m - 2) for m sides) is fitted within it.
    #[arg(long, value_name = "N", default_value_t = setback_step::DEFAULT_MAX_DEGREE as u32, value_parser = clap::value_parser!(u32).range(2..=64))]
    pub step_max_degree: u32,
    /// Largest distance of a STEP piece fitted within --step-max-degree
    /// from the exact piece, as a fraction of the model's size.
    #[arg(long, value_name = "T", default_value_t = setback_step::DEFAULT_TOLERANCE)]
    pub step_tolerance: f64,
    /// Mesh segments per S-patch side and across each edge blend.
    #[arg(long, value_name = "N", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub segments: u32,
    #[command(flatten)]
    pub picture: PictureArgs,
    /// Picture size in pixels.
    #[arg(long, value_name = "WxH", default_value = "800x640", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Also print the full continuity report (per seam, regularity, curvature).
    #[arg(long)]
    pub report: bool,
}

/// `setback sheet`.
#[derive(Debug, Args)]
#[command(after_help = SHEET_HELP, allow_negative_numbers = true)]
pub struct SheetArgs {
    /// A built-in example (repeat for several).
    #[arg(long, short = 'e', value_name = "NAME")]
    pub example: Vec<String>,
    /// A vertex spec file (repeat for several).
    #[arg(long, value_name = "FILE.json")]
    pub spec: Vec<PathBuf>,
    #[command(flatten)]
    pub overrides: Overrides,
    /// The sheet (.png).
    #[arg(short, long = "output", value_name = "FILE.png")]
    pub output: PathBuf,
    /// Pictures per row (default: up to 4).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=64))]
    pub columns: Option<u32>,
    #[command(flatten)]
    pub picture: PictureArgs,
    /// Size of each picture.
    #[arg(long, value_name = "WxH", default_value = "360x300", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Mesh segments per S-patch side.
    #[arg(long, value_name = "N", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub segments: u32,
}

/// `setback check`.
#[derive(Debug, Args)]
#[command(after_help = CHECK_HELP, allow_negative_numbers = true)]
pub struct CheckArgs {
    /// An exact-geometry JSON file.
    #[arg(value_name = "FILE.json")]
    pub file: PathBuf,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Samples per seam (the seam is checked at N+1 parameters).
    #[arg(long, value_name = "N", default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub samples: u32,
    /// Largest normal angle of a G1 seam, radians [default: 1e-9, or 1000
    /// rounding floors for a model far from the origin].
    #[arg(long, value_name = "RAD", value_parser = parse_positive)]
    pub angle_tol: Option<f64>,
    /// Largest gap, relative to the model's size [default: 1e-9, or 1000
    /// rounding floors for a model far from the origin].
    #[arg(long, value_name = "REL", value_parser = parse_positive)]
    pub gap_tol: Option<f64>,
}

/// `setback render`.
#[derive(Debug, Args)]
#[command(after_help = RENDER_HELP, allow_negative_numbers = true)]
pub struct RenderArgs {
    /// An exact-geometry .json file, or a mesh: .stl, .obj, .off, .ply, .glb
    /// or .gltf (every format setback writes).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// The picture (.png).
    #[arg(short, long = "output", value_name = "IMAGE.png")]
    pub output: PathBuf,
    /// Reflection lines instead of plain shading.
    #[arg(long)]
    pub zebra: bool,
    /// Draw the control nets of the curved patches (exact geometry only).
    #[arg(long)]
    pub net: bool,
    /// Direction from the object towards the eye, e.g. 1,-1,0.5 (need not
    /// be unit) [default: from outside the file's planes for exact
    /// geometry, 1,-1.3,0.9 for meshes].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_view, allow_hyphen_values = true)]
    pub view: Option<DVec3>,
    /// Picture size in pixels.
    #[arg(long, value_name = "WxH", default_value = "800x640", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Tessellation segments per patch side (exact geometry).
    #[arg(long, value_name = "N", default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=256))]
    pub segments: u32,
}

/// The largest picture side accepted.
pub const MAX_SIDE: u32 = 8192;

/// The largest smallest angle Delaunay refinement is asked for (degrees):
/// beyond about 30 degrees it need not end.
pub const MAX_FACE_ANGLE: f64 = 30.0;

fn parse_face_angle(text: &str) -> Result<f64, String> {
    let value = parse_positive(text)?;
    if value > MAX_FACE_ANGLE {
        return Err(format!("{value} is more than {MAX_FACE_ANGLE} degrees"));
    }
    Ok(value)
}

fn parse_number(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number"))?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err("not a finite number".into())
    }
}

/// A finite number.
pub fn parse_finite(text: &str) -> Result<f64, String> {
    parse_number(text)
}

/// A finite number above zero.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    let value = parse_number(text)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err("must be a positive number".into())
    }
}

/// A number in [0, 1).
pub fn parse_unit_interval(text: &str) -> Result<f64, String> {
    let value = parse_number(text)?;
    if (0.0..1.0).contains(&value) {
        Ok(value)
    } else {
        Err("must be at least 0 and below 1".into())
    }
}

/// The help of a `--mu` flag, with the range the library accepts.
fn mu_help(default: &str) -> String {
    let text = format!("The paper's mu on every edge, in [{MIN_MU}, 1)");
    if default.is_empty() {
        text
    } else {
        format!("{text} {default}")
    }
}

/// A mu the library accepts: in [`MIN_MU`], 1).
pub fn parse_mu(text: &str) -> Result<f64, String> {
    let value = parse_number(text)?;
    if (MIN_MU..1.0).contains(&value) {
        Ok(value)
    } else {
        Err(format!("must be in [{MIN_MU}, 1)"))
    }
}

/// A direction `X,Y,Z`: three finite numbers, not all zero; returned as a
/// unit vector.
pub fn parse_view(text: &str) -> Result<DVec3, String> {
    let bad = || format!("{text:?} is not a direction like 1,-1,0.5");
    let parts: Vec<&str> = text.split(',').collect();
    let [x, y, z] = parts[..] else {
        return Err(bad());
    };
    let mut v = [0.0; 3];
    for (value, part) in v.iter_mut().zip([x, y, z]) {
        *value = part.trim().parse().map_err(|_| bad())?;
    }
    let v = DVec3::from_array(v);
    if !v.is_finite() {
        return Err("the direction must be three finite numbers".into());
    }
    // Scaled first, so that 1e-300,0,0 and 1e300,1e300,0 work too.
    let largest = v.abs().max_element();
    match (v / largest).try_normalize() {
        Some(unit) if largest > 0.0 => Ok(unit),
        _ => Err("the direction must not be zero".into()),
    }
}

/// `WxH`, both sides from 16 to [`MAX_SIDE`] pixels.
pub fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("{text:?} is not a size like 800x600");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    let range = 16..=MAX_SIDE;
    if range.contains(&w) && range.contains(&h) {
        Ok((w, h))
    } else {
        Err(format!("each side must be 16 to {MAX_SIDE} pixels"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn numbers() {
        assert_eq!(parse_positive("2.5"), Ok(2.5));
        assert!(parse_positive("0").is_err());
        assert!(parse_positive("-1").is_err());
        assert_eq!(parse_positive("nan"), Err("not a finite number".into()));
        assert!(parse_positive("inf").is_err());
        assert!(parse_positive("one").is_err());
        assert!(parse_mu("1").is_err());
        assert_eq!(parse_mu("0.25"), Ok(0.25));
        assert_eq!(parse_mu("0.001"), Ok(MIN_MU));
        assert_eq!(parse_mu("0.0009"), Err("must be in [0.001, 1)".into()));
        assert!(parse_mu("0").is_err());
        assert_eq!(parse_view("0,0,2"), Ok(DVec3::Z));
        assert_eq!(parse_view(" -3, 0 ,0"), Ok(-DVec3::X));
        assert_eq!(parse_view("1e-300,0,0"), Ok(DVec3::X));
        assert!((parse_view("1e300,1e300,0").unwrap().length() - 1.0).abs() < 1e-15);
        assert!(parse_view("0,0,0").unwrap_err().contains("zero"));
        assert!(parse_view("nan,0,1").unwrap_err().contains("finite"));
        assert!(parse_view("inf,0,1").is_err());
        assert!(parse_view("1,0").is_err());
        assert!(parse_view("1,0,0,0").is_err());
        assert!(parse_view("x,0,0").is_err());
        assert_eq!(parse_unit_interval("0"), Ok(0.0));
        assert!(parse_unit_interval("1").is_err());
        assert_eq!(parse_finite("-3"), Ok(-3.0));
        assert_eq!(parse_size("360x300"), Ok((360, 300)));
        assert!(parse_size("360").is_err());
        assert!(parse_size("0x300").is_err());
        assert!(parse_size("100000x300").is_err());
    }
}
