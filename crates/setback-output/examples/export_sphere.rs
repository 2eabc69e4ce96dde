//! Writes a test sphere in every mesh format: `cargo run --example export_sphere -- DIR`.

use setback_output::{shapes, write_mesh, OutputFormat};
use std::fs::File;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    std::fs::create_dir_all(&dir)?;
    let mesh = shapes::sphere(12);
    for name in [
        "sphere.glb",
        "sphere.gltf",
        "sphere.obj",
        "sphere.stl",
        "sphere.ply",
        "sphere.png",
    ] {
        let path = dir.join(name);
        write_mesh(&mesh, OutputFormat::from_path(&path)?, File::create(&path)?)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
