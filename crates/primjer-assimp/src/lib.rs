//! primjerASSIMP of the course template: loads a model through assimp and prints what the file
//! holds, as the template did: meshes with their vertex and triangle counts, the first vertices and
//! polygons, and the materials with their Phong colours and texture files.
//!
//! A console program, not an [`irg_core::Exercise`]: it needs no window or GL context. The report
//! is built as text so tests can read it; [`cli`] prints it.

use std::fmt;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context as _;
use clap::Parser;
use irg_core::assets::import::{load_model, MaterialData, MeshData, ModelData};
use irg_core::assets::Assets;

/// The model shown when none is given, under `resources/`.
pub const DEFAULT_MODEL: &str = "glava/glava.obj";

/// How many vertices and polygons of each mesh are listed.
pub const LISTED: usize = 10;

/// The command line.
#[derive(Debug, Clone, Default, Parser)]
#[command(
    name = "primjer-assimp",
    about = "Prints the meshes, polygons and materials of a model file"
)]
pub struct Args {
    /// Model to read (any format assimp reads); default: resources/glava/glava.obj.
    pub model: Option<PathBuf>,
}

/// Parses the command line, prints the report on stdout and returns the exit code: 0, or 1 with the
/// reason on stderr when the model cannot be found or read (2 for a usage error, from clap).
pub fn cli() -> ExitCode {
    match run(&Args::parse()) {
        Ok(report) => {
            print!("{report}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Loads the model the arguments name (or [`DEFAULT_MODEL`]) and returns its report.
pub fn run(args: &Args) -> anyhow::Result<String> {
    let path = match &args.model {
        Some(path) => path.clone(),
        // Not canonicalised: on Windows that gives a `\\?\C:\...` path, no plainer to read, in
        // which a `/` (of `glava/glava.obj`, or of a folder in an OBJ's `mtllib`) is no separator.
        None => Assets::locate()
            .and_then(|assets| assets.resource(DEFAULT_MODEL))
            .context("the default model was not found; pass a model path")?,
    };
    report(&path)
}

/// Imports the model at `path` and describes it. The error names the file.
pub fn report(path: &Path) -> anyhow::Result<String> {
    let model = load_model(path)?;
    let mut text = String::new();
    // Writing into a String cannot fail.
    let _ = describe(&model, &mut text);
    Ok(text)
}

/// Writes the report of an imported model.
pub fn describe(model: &ModelData, out: &mut impl fmt::Write) -> fmt::Result {
    writeln!(out, "model: {}", model.path.display())?;
    writeln!(out, "meshes: {}", model.meshes.len())?;
    for (i, mesh) in model.meshes.iter().enumerate() {
        writeln!(out)?;
        describe_mesh(i, mesh, model, out)?;
    }
    writeln!(out)?;
    writeln!(out, "materials: {}", model.materials.len())?;
    for (i, material) in model.materials.iter().enumerate() {
        describe_material(i, material, out)?;
    }
    writeln!(out)?;
    if model.warnings.is_empty() {
        writeln!(out, "warnings: none")?;
    } else {
        writeln!(out, "warnings: {}", model.warnings.len())?;
        for w in &model.warnings {
            writeln!(out, "  {w}")?;
        }
    }
    Ok(())
}

fn describe_mesh(
    i: usize,
    mesh: &MeshData,
    model: &ModelData,
    out: &mut impl fmt::Write,
) -> fmt::Result {
    let material = model
        .materials
        .get(mesh.material_index)
        .map_or("?", |m| m.name.as_str());
    writeln!(out, "mesh {i} '{}':", mesh.name)?;
    writeln!(out, "  vertices: {}", mesh.positions.len())?;
    writeln!(out, "  triangles: {}", mesh.triangle_count())?;
    writeln!(out, "  material: {} '{material}'", mesh.material_index)?;
    list(out, "positions", &mesh.positions)?;
    list(out, "normals", &mesh.normals)?;
    list(out, "uvs", &mesh.uvs)?;
    let shown = mesh.triangle_count().min(LISTED);
    writeln!(
        out,
        "  first {shown} polygons (of {}):",
        mesh.triangle_count()
    )?;
    for (p, corners) in mesh.indices.chunks_exact(3).take(LISTED).enumerate() {
        writeln!(
            out,
            "    polygon {p}: indices {} {} {}",
            corners[0], corners[1], corners[2]
        )?;
        for (c, &index) in corners.iter().enumerate() {
            let v = index as usize;
            writeln!(
                out,
                "      corner {c}: position {}  uv {}  normal {}",
                mesh.positions[v],
                shown_or_dash(mesh.uvs.get(v)),
                shown_or_dash(mesh.normals.get(v)),
            )?;
        }
    }
    Ok(())
}

/// The first [`LISTED`] entries of a per-vertex array, or why there are none.
fn list<T: fmt::Display>(out: &mut impl fmt::Write, label: &str, values: &[T]) -> fmt::Result {
    if values.is_empty() {
        return writeln!(out, "  {label}: none in the file");
    }
    writeln!(
        out,
        "  first {} {label} (of {}):",
        values.len().min(LISTED),
        values.len()
    )?;
    for (i, v) in values.iter().take(LISTED).enumerate() {
        writeln!(out, "    [{i}] {v}")?;
    }
    Ok(())
}

fn shown_or_dash<T: fmt::Display>(value: Option<&T>) -> String {
    value.map_or_else(|| "-".to_owned(), T::to_string)
}

fn describe_material(i: usize, material: &MaterialData, out: &mut impl fmt::Write) -> fmt::Result {
    writeln!(out, "material {i} '{}':", material.name)?;
    writeln!(out, "  ambient: {}", material.ambient)?;
    writeln!(out, "  diffuse: {}", material.diffuse)?;
    writeln!(out, "  specular: {}", material.specular)?;
    writeln!(out, "  shininess: {}", material.shininess)?;
    writeln!(out, "  emissive: {}", material.emissive)?;
    if material.textures.is_empty() {
        return writeln!(out, "  textures: none");
    }
    writeln!(out, "  textures: {}", material.textures.len())?;
    for (kind, path) in &material.textures {
        writeln!(
            out,
            "    {kind:?}: {} ({})",
            path.display(),
            texture_state(path)
        )?;
    }
    Ok(())
}

/// Whether the file is there and decodes, as the exercises will need it to.
fn texture_state(path: &Path) -> String {
    if !path.is_file() {
        return "missing".to_owned();
    }
    match image::open(path) {
        Ok(image) => format!(
            "exists, loads: {}x{} {:?}",
            image.width(),
            image.height(),
            image.color()
        ),
        Err(e) => format!("exists, does not load: {e}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texture_state_tells_missing_broken_and_good_apart() {
        let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let dir = tmp.path();
        let (good, broken) = (dir.join("good.png"), dir.join("broken.png"));
        image::RgbImage::new(3, 2)
            .save(&good)
            .unwrap_or_else(|e| panic!("{e}"));
        std::fs::write(&broken, b"not a png").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(texture_state(&good), "exists, loads: 3x2 Rgb8");
        assert!(texture_state(&broken).starts_with("exists, does not load"));
        assert_eq!(texture_state(&dir.join("none.png")), "missing");
    }
}
