//! `setback demo` (and `setback` alone): every catalog example blended and
//! written as meshes, exact JSON and pictures, the paper's Fig. 1 and
//! parameter-study sheets, a few built-in solids rounded whole (as
//! `setback round` does), and the continuity report of every blend.

use crate::cli::{DemoArgs, Overrides, PictureArgs};
use crate::cmd::round::{compute, solid_bytes, solid_look, Model, SeamSummary, Want};
use crate::cmd::sheet::captioned;
use crate::failure::{Failure, Outcome};
use crate::picture::tile;
use crate::report::{full_report, report, RINGS, SAMPLES};
use crate::source;
use crate::write::{blend_bytes, blend_mesh, create_dir, write_file};
use rayon::prelude::*;
use setback_blend::catalog;
use setback_output::{Image, OutputFormat, SolidMeshOptions};
use setback_solid::RoundOptions;
use std::path::Path;
use std::time::Instant;

/// The parameter-study sheets: file name and the examples side by side.
pub const STUDIES: [(&str, &[&str]); 3] = [
    ("mu", &["suitcase-mu13", "suitcase-mu78"]),
    ("fullness", &["suitcase-full0", "suitcase-full1"]),
    (
        "concave",
        &[
            "concave150-one",
            "concave150-two",
            "concave90-one",
            "concave90-two",
        ],
    ),
];

/// The whole solids rounded: file name, built-in shape, radius.
pub const SOLIDS: [(&str, &str, f64); 3] = [
    ("lbracket", "l_bracket", 0.1),
    ("menger1", "menger:1", 0.15),
    ("threebeam", "three_beam", 0.2),
];

/// The formats every solid is written in (and shaded and zebra pictures).
const SOLID_FORMATS: [OutputFormat; 3] = [OutputFormat::Glb, OutputFormat::Stl, OutputFormat::Json];

/// The mesh formats every example is written in.
const MESHES: [OutputFormat; 3] = [OutputFormat::Glb, OutputFormat::Obj, OutputFormat::Stl];

/// What one example left behind.
struct Done {
    name: &'static str,
    /// Captioned shaded and zebra pictures, for the sheets.
    shaded: (Image, String),
    zebra: (Image, String),
    report: String,
    max_gap: f64,
    max_angle: f64,
    regular: bool,
    expect_regular: bool,
    main: bool,
}

/// Runs the subcommand.
pub fn run(args: &DemoArgs) -> Outcome {
    let start = Instant::now();
    let out = &args.out;
    for sub in ["meshes", "exact", "pictures", "sheets", "solids"] {
        create_dir(&out.join(sub))?;
    }
    let examples = catalog::examples();
    let done = examples
        .par_iter()
        .map(|ex| one(ex, out, args.size))
        .collect::<Result<Vec<Done>, Failure>>()?;
    let solids = SOLIDS
        .par_iter()
        .map(|s| solid(*s, out, args.size))
        .collect::<Result<Vec<SeamSummary>, Failure>>()?;

    let sheet = |file: &str, pictures: Vec<(Image, String)>, columns: u32| -> Outcome {
        let mut bytes = Vec::new();
        tile(pictures, Some(columns))
            .write_png(&mut bytes)
            .map_err(|e| Failure::new(crate::failure::Exit::Internal, e))?;
        write_file(&out.join("sheets").join(file), &bytes)
    };
    let main: Vec<&Done> = done.iter().filter(|d| d.main).collect();
    sheet(
        "fig1.png",
        main.iter().map(|d| d.shaded.clone()).collect(),
        4,
    )?;
    sheet(
        "fig1-zebra.png",
        main.iter().map(|d| d.zebra.clone()).collect(),
        4,
    )?;
    for (file, names) in STUDIES {
        let pictures = names
            .iter()
            .filter_map(|n| done.iter().find(|d| d.name == *n))
            .map(|d| d.shaded.clone())
            .collect();
        sheet(&format!("{file}.png"), pictures, names.len() as u32)?;
    }

    let mut text = format!(
        "setback demo: the continuity report of every catalog blend\n\
         (seams sampled at {} parameters with exact derivatives; regularity on {RINGS} rings)\n\n",
        SAMPLES + 1
    );
    for d in &done {
        text.push_str(&d.report);
        text.push('\n');
    }
    text.push_str("Whole solids rounded (`setback round SHAPE --radius R`), every seam:\n");
    for ((name, shape, radius), s) in SOLIDS.iter().zip(&solids) {
        text.push_str(&format!(
            "{name}: {shape} with radius {radius}: {} seams, max gap {:.1e}, max angle {:.1e} rad, {}\n",
            s.count,
            s.max_gap,
            s.max_angle,
            if s.failed == 0 { "all meet their claims".to_string() } else { format!("{} FAIL", s.failed) }
        ));
    }
    write_file(&out.join("report.txt"), text.as_bytes())?;

    let n = done.len();
    let max_gap = done
        .iter()
        .map(|d| d.max_gap)
        .chain(solids.iter().map(|s| s.max_gap))
        .fold(0.0, f64::max);
    let max_angle = done
        .iter()
        .map(|d| d.max_angle)
        .chain(solids.iter().map(|s| s.max_angle))
        .fold(0.0, f64::max);
    let irregular: Vec<String> = done
        .iter()
        .filter(|d| !d.regular)
        .map(|d| match d.expect_regular {
            true => format!("{} (unexpected)", d.name),
            false => format!("{} (a study of what goes wrong)", d.name),
        })
        .collect();
    let dir = out.display();
    say!(
        "setback demo: {n} catalog blends and {} rounded solids in {dir}/ ({:.1} s)",
        SOLIDS.len(),
        start.elapsed().as_secs_f64()
    );
    say!(
        "  meshes/     NAME.glb, NAME.obj, NAME.stl ({} files)",
        3 * n
    );
    say!("  exact/      NAME.json, exact geometry ({n} files; try `setback check {dir}/exact/suitcase.json`)");
    say!(
        "  pictures/   NAME.png shaded, NAME-zebra.png reflection lines ({} files)",
        2 * n
    );
    say!("  sheets/     fig1.png, fig1-zebra.png, mu.png, fullness.png, concave.png");
    let names: Vec<&str> = SOLIDS.iter().map(|s| s.0).collect();
    say!(
        "  solids/     {}: whole solids rounded, NAME.glb, .stl, .json, .png, -zebra.png ({} files)",
        names.join(", "),
        5 * SOLIDS.len()
    );
    say!(
        "  report.txt  every seam: max gap {max_gap:.1e}, max angle {max_angle:.1e} rad; {} of {n} S-patches regular{}",
        n - irregular.len(),
        if irregular.is_empty() {
            String::new()
        } else {
            format!("; not: {}", irregular.join(", "))
        }
    );
    Ok(())
}

/// Rounds, writes and draws one built-in solid; its seam check.
fn solid(
    (name, shape, radius): (&str, &str, f64),
    out: &Path,
    size: (u32, u32),
) -> Result<SeamSummary, Failure> {
    let soup = setback_solid::shapes::by_name(shape).expect("a built-in shape");
    let want = Want {
        mesh: true,
        document: true,
        check: true,
        progress: false,
        timings: false,
        step: None,
    };
    let model = Model {
        label: shape,
        soup: &soup,
        source: None,
    };
    let r = compute(
        &model,
        &setback_solid::BuildOptions::default(),
        &RoundOptions::new(radius),
        &SolidMeshOptions::default(),
        want,
        None,
    )?;
    let dir = out.join("solids");
    let look = solid_look(size, false, None);
    for format in SOLID_FORMATS {
        let bytes = solid_bytes(&r, format, &look)?;
        write_file(&dir.join(format!("{name}.{}", format.extension())), &bytes)?;
    }
    for (zebra, suffix) in [(false, ""), (true, "-zebra")] {
        let bytes = solid_bytes(&r, OutputFormat::Png, &solid_look(size, zebra, None))?;
        write_file(&dir.join(format!("{name}{suffix}.png")), &bytes)?;
    }
    Ok(r.seams.expect("checked"))
}

/// Blends, writes and draws one example.
fn one(ex: &catalog::Example, out: &Path, size: (u32, u32)) -> Result<Done, Failure> {
    let named = source::example(ex.name, &Overrides::default())?;
    let blend = &named.blend;
    let mesh = blend_mesh(ex.name, blend, 16)?;
    let plain = PictureArgs {
        zebra: false,
        net: false,
        view: None,
    };
    let zebra = PictureArgs {
        zebra: true,
        net: false,
        view: None,
    };
    let shaded = captioned(&named, &mesh, &plain, size);
    let striped = captioned(&named, &mesh, &zebra, size);
    let look = crate::picture::blend_look(blend, &plain, size);
    for format in MESHES {
        let path = out
            .join("meshes")
            .join(format!("{}.{}", ex.name, format.extension()));
        write_file(&path, &blend_bytes(blend, &mesh, format, &look)?)?;
    }
    let json = blend_bytes(blend, &mesh, OutputFormat::Json, &look)?;
    write_file(&out.join("exact").join(format!("{}.json", ex.name)), &json)?;
    for (picture, suffix) in [(&shaded.0, ""), (&striped.0, "-zebra")] {
        let mut bytes = Vec::new();
        picture
            .write_png(&mut bytes)
            .map_err(|e| Failure::new(crate::failure::Exit::Internal, e))?;
        write_file(
            &out.join("pictures")
                .join(format!("{}{suffix}.png", ex.name)),
            &bytes,
        )?;
    }
    let r = report(blend);
    Ok(Done {
        name: ex.name,
        report: full_report(ex.name, blend, &r),
        max_gap: r.max_gap(),
        max_angle: r.max_angle(),
        regular: r.regularity.is_regular(),
        expect_regular: ex.expect_regular,
        main: !ex.summary.starts_with("study"),
        shaded,
        zebra: striped,
    })
}
