//! Mesh preparation against the assimp import it follows: a generated OBJ
//! of about a million triangles is (a) imported by assimp (`load_model`), then (b) prepared by our
//! code as `Mesh::new` does before the upload: meshes merged, tangent frames, attributes
//! interleaved. (Lab 4's normalisation, one matrix over the positions, and lab 8's vertex normals
//! by formula 8.1 are the labs' own code, `vjezba4::normalize` and `vjezba8c::vertex_normals`, not
//! the template's; a mesh without normals in its file gets zero normals here, as in `Mesh::new`.)
//! Both are timed in the same run
//! and the ratio ours / import is printed; the goal is below 25 %. CPU only, no GL.
//!
//! Criterion then times the stages of (b) separately, with few samples. Without `--bench` (as
//! `cargo test --benches` runs it) a small mesh is used, so the smoke run stays quick.

use std::fs::File;
use std::hint::black_box;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{criterion_group, Criterion, Throughput};
use irg_core::assets::import::{load_model, MeshData, ModelData};
use irg_core::glam::Vec3;
use irg_core::scene::{interleave, merge_meshes, tangent_frames};

/// Quads per side of the grid: 2 * 708^2 = 1,002,528 triangles.
const QUADS: usize = 708;
/// Quads per side for the quick run without `--bench`.
const QUADS_SMOKE: usize = 40;

/// Writes a gently waved grid of `n` x `n` quads, two triangles each, as `v` and `f` lines (no
/// normals: the importer leaves them to us, as for a file without `vn`).
fn write_grid(path: &Path, n: usize) -> std::io::Result<()> {
    let mut out = BufWriter::new(File::create(path)?);
    let step = 10.0 / n as f32;
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f32 * step, j as f32 * step);
            let z = 0.3 * (x * 1.7).sin() * (y * 1.3).cos();
            writeln!(out, "v {x:.5} {y:.5} {z:.5}")?;
        }
    }
    let id = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            writeln!(out, "f {a} {b} {c}\nf {a} {c} {d}")?;
        }
    }
    out.flush()
}

/// Our part: what `Mesh::new` computes on the CPU before the upload.
fn prepare(model: &ModelData) -> Vec<f32> {
    let mesh = merge_meshes(model);
    let normals = normals_of(&mesh);
    let tangents = tangent_frames(&normals, &mesh.tangents, &mesh.bitangents);
    interleave(&mesh.positions, &normals, &mesh.uvs, &tangents)
}

/// The file's normals, or zeros as `Mesh::new` gives a mesh before a lab's formula does.
fn normals_of(mesh: &MeshData) -> Vec<Vec3> {
    if mesh.normals.is_empty() {
        vec![Vec3::ZERO; mesh.positions.len()]
    } else {
        mesh.normals.clone()
    }
}

/// Best of `runs` timings: the least disturbed measurement.
fn best_of(runs: usize, mut f: impl FnMut()) -> Duration {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

struct Fixture {
    // Removes the folder and the grid when the fixture is dropped.
    _dir: tempfile::TempDir,
    path: PathBuf,
    model: ModelData,
}

impl Fixture {
    fn new(quads: usize) -> Fixture {
        let dir = tempfile::Builder::new()
            .prefix("irg-mesh-prep-")
            .tempdir()
            .unwrap_or_else(|e| panic!("cannot create a temporary folder: {e}"));
        let path = dir.path().join("grid.obj");
        let t = Instant::now();
        write_grid(&path, quads).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
        println!(
            "wrote {} ({:.1} MB) in {:?}",
            path.display(),
            bytes as f64 / 1e6,
            t.elapsed()
        );
        let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
        Fixture {
            _dir: dir,
            path,
            model,
        }
    }

    fn triangles(&self) -> usize {
        self.model.meshes.iter().map(MeshData::triangle_count).sum()
    }
}

fn print_ratio(fx: &Fixture, runs: usize) {
    let import = best_of(runs, || {
        black_box(load_model(black_box(&fx.path)).unwrap_or_else(|e| panic!("{e}")));
    });
    let ours = best_of(runs.max(3), || {
        black_box(prepare(black_box(&fx.model)));
    });
    let vertices: usize = fx.model.meshes.iter().map(|m| m.positions.len()).sum();
    println!(
        "mesh_prep: {} triangles, {vertices} vertices: assimp import {import:?}, our preparation {ours:?}",
        fx.triangles()
    );
    let ratio = ours.as_secs_f64() / import.as_secs_f64();
    println!(
        "mesh_prep: ratio ours/import = {:.1} % (goal < 25 %: {})",
        ratio * 100.0,
        if ratio < 0.25 { "met" } else { "MISSED" }
    );
}

fn bench_stages(c: &mut Criterion, fx: &Fixture) {
    let mut group = c.benchmark_group("mesh_prep");
    group.throughput(Throughput::Elements(fx.triangles() as u64));
    let merged = merge_meshes(&fx.model);
    let normals = normals_of(&merged);
    group.bench_function("merge_meshes", |b| {
        b.iter(|| merge_meshes(black_box(&fx.model)))
    });
    let frames = tangent_frames(&normals, &merged.tangents, &merged.bitangents);
    group.bench_function("interleave", |b| {
        b.iter(|| interleave(black_box(&merged.positions), &normals, &merged.uvs, &frames))
    });
    group.bench_function("all_of_ours", |b| b.iter(|| prepare(black_box(&fx.model))));
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1))
}

fn benches(c: &mut Criterion) {
    let bench = std::env::args().any(|a| a == "--bench");
    let fx = Fixture::new(if bench { QUADS } else { QUADS_SMOKE });
    print_ratio(&fx, if bench { 3 } else { 1 });
    bench_stages(c, &fx);
}

criterion_group! {
    name = group;
    config = config();
    targets = benches
}

fn main() {
    group();
    Criterion::default().configure_from_args().final_summary();
}
