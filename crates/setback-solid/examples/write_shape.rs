//! Writes a built-in shape as a polyhedron file, so that other programs
//! (Open CASCADE in `scripts/bench_whole_command.py`) start from the same
//! input as `setback round`.
//!
//! ```sh
//! cargo run --release -p setback-solid --example write_shape -- menger:2 menger2.obj
//! ```
//! The extension picks the format: `.obj`, `.off` or `.stl` (binary).

use setback_solid::shapes;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [name, path] = args.as_slice() else {
        eprintln!("usage: write_shape NAME FILE.{{obj,off,stl}}");
        return ExitCode::from(2);
    };
    let Some(soup) = shapes::by_name(name) else {
        eprintln!("no built-in shape {name:?}");
        return ExitCode::from(2);
    };
    let bytes = match path.rsplit_once('.').map(|(_, e)| e.to_ascii_lowercase()) {
        Some(e) if e == "obj" => soup.to_obj_string().into_bytes(),
        Some(e) if e == "off" => soup.to_off_string().into_bytes(),
        Some(e) if e == "stl" => soup.to_stl_binary(),
        _ => {
            eprintln!("{path}: the extension must be .obj, .off or .stl");
            return ExitCode::from(2);
        }
    };
    if let Err(e) = std::fs::write(path, bytes) {
        eprintln!("{path}: {e}");
        return ExitCode::from(4);
    }
    ExitCode::SUCCESS
}
