//! No model file makes `load_model` panic or hang: a generated corpus of broken OBJ, MTL, PLY, STL
//! and OFF files, and random corruptions of valid ones, each gives an `Ok` model whose data is
//! consistent or an `ImportError` naming the file, within a time limit.
//!
//! Every file lives in a `tempfile` folder that is removed when the case ends, also when it fails.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::thread;
use std::time::{Duration, Instant};

use irg_core::assets::import::{load_model, ImportError, ModelData};
use proptest::prelude::*;
use proptest::sample::Index;
use proptest::test_runner::Config;

/// Far above the few milliseconds any of these files takes, far below "the program hangs".
const LIMIT: Duration = Duration::from_secs(10);

// ---------------------------------------------------------------------------------------------
// Valid files, the material every corruption starts from.

const CUBE_POSITIONS: [[f32; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 0.0],
    [1.0, 0.0, 1.0],
    [1.0, 1.0, 0.0],
    [1.0, 1.0, 1.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 1.0],
];

/// Zero-based triangles of the cube.
const CUBE_TRIANGLES: [[u32; 3]; 12] = [
    [0, 2, 1],
    [2, 3, 1],
    [2, 4, 3],
    [4, 5, 3],
    [4, 6, 5],
    [6, 7, 5],
    [6, 0, 7],
    [0, 1, 7],
    [0, 4, 2],
    [0, 6, 4],
    [1, 3, 5],
    [1, 5, 7],
];

fn obj_text(material: bool) -> String {
    let mut s = String::new();
    if material {
        s.push_str("mtllib m.mtl\n");
    }
    s.push_str("o cube\n");
    for p in CUBE_POSITIONS {
        s.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    s.push_str("vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n");
    if material {
        s.push_str("usemtl Skin\n");
    }
    for t in CUBE_TRIANGLES {
        s.push_str(&format!(
            "f {}/1/1 {}/2/1 {}/3/1\n",
            t[0] + 1,
            t[1] + 1,
            t[2] + 1
        ));
    }
    s
}

const MTL: &str = "newmtl Skin\nNs 10\nKa 0.1 0.1 0.1\nKd 0.5 0.4 0.1\nKs 0.2 0.2 0.2\n\
    map_Kd tex.png\nmap_bump textures\\\\bump.png\n";

fn ply_header(format: &str, vertices: u64, faces: u64) -> String {
    format!(
        "ply\nformat {format} 1.0\ncomment generated\nelement vertex {vertices}\n\
         property float x\nproperty float y\nproperty float z\nelement face {faces}\n\
         property list uchar int vertex_indices\nend_header\n"
    )
}

fn ply_ascii() -> Vec<u8> {
    let mut s = ply_header("ascii", 8, 12);
    for p in CUBE_POSITIONS {
        s.push_str(&format!("{} {} {}\n", p[0], p[1], p[2]));
    }
    for t in CUBE_TRIANGLES {
        s.push_str(&format!("3 {} {} {}\n", t[0], t[1], t[2]));
    }
    s.into_bytes()
}

fn ply_binary_body(positions: &[[f32; 3]], triangles: &[[i32; 3]]) -> Vec<u8> {
    let mut b = Vec::new();
    for p in positions {
        for c in p {
            b.extend_from_slice(&c.to_le_bytes());
        }
    }
    for t in triangles {
        b.push(3);
        for i in t {
            b.extend_from_slice(&i.to_le_bytes());
        }
    }
    b
}

fn cube_triangles_i32() -> Vec<[i32; 3]> {
    CUBE_TRIANGLES.iter().map(|t| t.map(|i| i as i32)).collect()
}

fn ply_binary() -> Vec<u8> {
    let mut b = ply_header("binary_little_endian", 8, 12).into_bytes();
    b.extend(ply_binary_body(&CUBE_POSITIONS, &cube_triangles_i32()));
    b
}

fn cube_corners() -> Vec<[[f32; 3]; 3]> {
    CUBE_TRIANGLES
        .iter()
        .map(|t| t.map(|i| CUBE_POSITIONS[i as usize]))
        .collect()
}

fn stl_ascii_of(name: &[u8], triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = b"solid ".to_vec();
    b.extend_from_slice(name);
    b.push(b'\n');
    for t in triangles {
        let mut s = String::from(" facet normal 0 0 0\n  outer loop\n");
        for v in t {
            s.push_str(&format!("   vertex {} {} {}\n", v[0], v[1], v[2]));
        }
        s.push_str("  endloop\n endfacet\n");
        b.extend_from_slice(s.as_bytes());
    }
    b.extend_from_slice(b"endsolid ");
    b.extend_from_slice(name);
    b.push(b'\n');
    b
}

fn stl_ascii() -> Vec<u8> {
    stl_ascii_of(b"cube", &cube_corners())
}

/// Binary STL: an 80-byte header that must not start with `solid`, a triangle count, then 50 bytes
/// per triangle.
fn stl_binary_of(count: u32, triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![b' '; 80];
    b[..6].copy_from_slice(b"binary");
    b.extend_from_slice(&count.to_le_bytes());
    for t in triangles {
        for c in [0.0f32; 3] {
            b.extend_from_slice(&c.to_le_bytes());
        }
        for v in t {
            for c in v {
                b.extend_from_slice(&c.to_le_bytes());
            }
        }
        b.extend_from_slice(&0u16.to_le_bytes());
    }
    b
}

fn stl_binary() -> Vec<u8> {
    let t = cube_corners();
    stl_binary_of(t.len() as u32, &t)
}

fn off_of(counts: &str, positions: &[String], faces: &[&str]) -> Vec<u8> {
    let mut s = format!("OFF\n{counts}\n");
    for p in positions {
        s.push_str(p);
        s.push('\n');
    }
    for f in faces {
        s.push_str(f);
        s.push('\n');
    }
    s.into_bytes()
}

fn cube_position_lines() -> Vec<String> {
    CUBE_POSITIONS
        .iter()
        .map(|p| format!("{} {} {}", p[0], p[1], p[2]))
        .collect()
}

fn off() -> Vec<u8> {
    let faces: Vec<String> = CUBE_TRIANGLES
        .iter()
        .map(|t| format!("3 {} {} {}", t[0], t[1], t[2]))
        .collect();
    let faces: Vec<&str> = faces.iter().map(String::as_str).collect();
    off_of("8 12 0", &cube_position_lines(), &faces)
}

// ---------------------------------------------------------------------------------------------
// Cases: the files of one folder and which of them is the model.

/// What a case's folder holds besides the model.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Setting {
    /// Only the model file.
    Alone,
    /// The model is an OBJ naming the material file under test, beside its textures.
    WithObj,
}

/// Which outcome a file must have.
#[derive(Clone, Copy, Debug)]
enum Expect {
    /// `Ok` with consistent data or any `ImportError`.
    Either,
    /// An `ImportError` for which the predicate holds.
    Err(fn(&ImportError) -> bool),
    /// A usable model.
    Ok,
}

struct Case {
    what: String,
    /// Extension of the file under test (`mtl` for a material file used by an OBJ).
    ext: &'static str,
    bytes: Vec<u8>,
    setting: Setting,
    expect: Expect,
}

impl Case {
    fn new(what: impl Into<String>, ext: &'static str, bytes: impl Into<Vec<u8>>) -> Self {
        Self {
            what: what.into(),
            ext,
            bytes: bytes.into(),
            setting: if ext == "mtl" {
                Setting::WithObj
            } else {
                Setting::Alone
            },
            expect: Expect::Either,
        }
    }

    fn expect(mut self, expect: Expect) -> Self {
        self.expect = expect;
        self
    }
}

/// A valid file of each kind the corpus corrupts.
fn bases() -> Vec<(&'static str, &'static str, Vec<u8>)> {
    vec![
        ("obj", "obj", obj_text(false).into_bytes()),
        ("mtl", "mtl", MTL.as_bytes().to_vec()),
        ("ascii ply", "ply", ply_ascii()),
        ("binary ply", "ply", ply_binary()),
        ("ascii stl", "stl", stl_ascii()),
        ("binary stl", "stl", stl_binary()),
        ("off", "off", off()),
    ]
}

/// Writes the case's files into `dir` and returns the path to give `load_model`.
fn write_case(dir: &Path, case: &Case) -> PathBuf {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        path
    };
    match case.setting {
        Setting::Alone => write(&format!("model.{}", case.ext), &case.bytes),
        Setting::WithObj => {
            write("m.mtl", &case.bytes);
            write("tex.png", b"png");
            std::fs::create_dir_all(dir.join("textures")).unwrap_or_else(|e| panic!("{e}"));
            write("textures/bump.png", b"png");
            write("m.obj", obj_text(true).as_bytes())
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Loading under a time limit, and what a result must satisfy.

/// `load_model` on a worker thread: a hang fails the test with the case's description instead of
/// stalling the whole run, and a panic is told apart from an error.
fn load_within(path: &Path, what: &str) -> Result<ModelData, ImportError> {
    let (tx, rx) = mpsc::channel();
    let owned = path.to_path_buf();
    let worker = thread::Builder::new()
        .name(format!("load {what}"))
        .spawn(move || {
            let _ = tx.send(load_model(&owned));
        })
        .unwrap_or_else(|e| panic!("cannot start a loader thread: {e}"));
    let started = Instant::now();
    match rx.recv_timeout(LIMIT) {
        Ok(result) => {
            let _ = worker.join();
            result
        }
        Err(RecvTimeoutError::Timeout) => {
            panic!(
                "{what}: load_model took more than {LIMIT:?} on {}",
                path.display()
            )
        }
        Err(RecvTimeoutError::Disconnected) => panic!(
            "{what}: load_model panicked on {} after {:?}",
            path.display(),
            started.elapsed()
        ),
    }
}

/// The data of an `Ok` model is what every lab relies on: finite positions, indices in range,
/// per-vertex arrays of the vertex count, a material for every mesh.
fn assert_consistent(what: &str, model: &ModelData) {
    assert!(!model.meshes.is_empty(), "{what}: a model without meshes");
    assert!(
        !model.materials.is_empty(),
        "{what}: a model without materials"
    );
    for (m, mesh) in model.meshes.iter().enumerate() {
        let n = mesh.positions.len();
        assert!(
            !mesh.indices.is_empty() && mesh.indices.len() % 3 == 0,
            "{what}: mesh {m} has {} indices",
            mesh.indices.len()
        );
        if let Some(i) = mesh.indices.iter().find(|&&i| i as usize >= n) {
            panic!("{what}: mesh {m} has index {i} with {n} vertices");
        }
        if let Some(p) = mesh.positions.iter().find(|p| !p.is_finite()) {
            panic!("{what}: mesh {m} has the position {p}");
        }
        for (label, len) in [
            ("normals", mesh.normals.len()),
            ("uvs", mesh.uvs.len()),
            ("tangents", mesh.tangents.len()),
            ("bitangents", mesh.bitangents.len()),
        ] {
            assert!(
                len == 0 || len == n,
                "{what}: mesh {m} has {len} {label} for {n} vertices"
            );
        }
        assert!(
            mesh.material_index < model.materials.len(),
            "{what}: mesh {m} uses material {} of {}",
            mesh.material_index,
            model.materials.len()
        );
    }
}

/// Loads `path` and checks the outcome; returns `Ok` or the error's variant name.
fn check(what: &str, path: &Path, expect: Expect) -> String {
    match load_within(path, what) {
        Ok(model) => {
            assert!(
                !matches!(expect, Expect::Err(_)),
                "{what}: expected an error, got a model with {} meshes",
                model.meshes.len()
            );
            assert_consistent(what, &model);
            "Ok".to_owned()
        }
        Err(e) => {
            assert!(!matches!(expect, Expect::Ok), "{what}: {e}");
            if let Expect::Err(accept) = expect {
                assert!(accept(&e), "{what}: unexpected error {e:?}");
            }
            let message = e.to_string();
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            assert!(
                message.contains(&name),
                "{what}: the message does not name {name}: {message}"
            );
            assert!(!message.contains('\n'), "{what}: not one line: {message}");
            let variant = format!("{e:?}");
            variant
                .split([' ', '{', '('])
                .next()
                .unwrap_or_default()
                .to_owned()
        }
    }
}

fn run_case(case: &Case) -> String {
    let dir = tempfile::Builder::new()
        .prefix("irg-corpus-")
        .tempdir()
        .unwrap_or_else(|e| panic!("{e}"));
    let path = write_case(dir.path(), case);
    check(&case.what, &path, case.expect)
}

// ---------------------------------------------------------------------------------------------
// The generated corpus.

/// A small deterministic generator, so the corpus is the same on every run.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.next() as u8).collect()
    }
}

fn is_empty(e: &ImportError) -> bool {
    matches!(e, ImportError::Empty { .. })
}

/// What russimp's panic on a name that is not UTF-8 must become.
fn is_importer_failure(e: &ImportError) -> bool {
    matches!(e, ImportError::ImporterFailed { .. }) && e.to_string().contains("importer")
}

fn is_non_finite(e: &ImportError) -> bool {
    matches!(e, ImportError::NonFinite { .. })
}

fn truncations(cases: &mut Vec<Case>) {
    for (label, ext, bytes) in bases() {
        // Every byte of the header region, where parsers decide what follows, then evenly spread
        // points through the rest.
        let len = bytes.len();
        let mut cuts: Vec<usize> = (1..len.min(40)).step_by(3).collect();
        cuts.extend((1..24).map(|k| k * len / 24));
        cuts.sort_unstable();
        cuts.dedup();
        for cut in cuts {
            cases.push(Case::new(
                format!("{label} cut at byte {cut} of {len}"),
                ext,
                &bytes[..cut],
            ));
        }
    }
}

fn random_files(cases: &mut Vec<Case>) {
    let mut rng = SplitMix(0x1ab4);
    for ext in ["obj", "mtl", "ply", "stl", "off", "xyz"] {
        for n in [1, 7, 84, 100, 4096] {
            cases.push(Case::new(
                format!("{n} random bytes as .{ext}"),
                ext,
                rng.bytes(n),
            ));
        }
    }
    // Random bytes behind a valid start, so the reader gets past its format check.
    let starts: [(&str, &str, Vec<u8>); 5] = [
        (
            "ascii ply header",
            "ply",
            ply_header("ascii", 8, 12).into_bytes(),
        ),
        (
            "binary ply header",
            "ply",
            ply_header("binary_little_endian", 8, 12).into_bytes(),
        ),
        ("binary stl header", "stl", stl_binary_of(12, &[])),
        (
            "ascii stl start",
            "stl",
            b"solid x\n facet normal 0 0 1\n".to_vec(),
        ),
        ("off counts", "off", b"OFF\n8 12 0\n".to_vec()),
    ];
    for (label, ext, start) in starts {
        for n in [3, 200, 2000] {
            let mut bytes = start.clone();
            bytes.extend(rng.bytes(n));
            cases.push(Case::new(
                format!("{label} then {n} random bytes"),
                ext,
                bytes,
            ));
        }
    }
}

fn non_utf8_names(cases: &mut Vec<Case>) {
    let obj = obj_text(false);
    for keyword in ["o", "g", "usemtl", "s", "mtllib"] {
        let text = obj.replacen("o cube\n", &format!("{keyword} caf\u{1}\n"), 1);
        let case = Case::new(
            format!("obj with a Latin-1 `{keyword}` name"),
            "obj",
            text.into_bytes().latin1(),
        );
        // Mesh and material names reach russimp, which panics on them; the others never do.
        cases.push(if ["o", "g", "usemtl"].contains(&keyword) {
            case.expect(Expect::Err(is_importer_failure))
        } else {
            case
        });
    }
    for (keyword, line) in [
        ("newmtl", "newmtl caf\u{1}\n"),
        ("map_Kd", "map_Kd caf\u{1}.png\n"),
        ("map_bump", "map_bump caf\u{1}.png\n"),
    ] {
        let text = format!("{MTL}{line}");
        let text = if keyword == "newmtl" {
            MTL.replacen("newmtl Skin\n", line, 1)
        } else {
            text
        };
        cases.push(
            Case::new(
                format!("mtl with a Latin-1 `{keyword}` name"),
                "mtl",
                text.into_bytes().latin1(),
            )
            .expect(Expect::Err(is_importer_failure)),
        );
    }
    cases.push(Case::new(
        "ascii stl with a Latin-1 solid name",
        "stl",
        stl_ascii_of(b"caf\xe9", &cube_corners()),
    ));
    let ply = String::from_utf8(ply_ascii()).unwrap_or_else(|e| panic!("{e}"));
    cases.push(Case::new(
        "ascii ply with a Latin-1 comment",
        "ply",
        ply.replacen("comment generated", "comment caf\u{1}", 1)
            .into_bytes()
            .latin1(),
    ));
    // An embedded-texture reference that is not a number (`*` then text).
    cases.push(Case::new(
        "mtl with map_Kd *abc",
        "mtl",
        format!("{MTL}map_Ks *abc\n"),
    ));
}

/// `\u{1}` in the generated texts stands for the Latin-1 byte 0xE9 (`é`), which no `String` holds.
trait Latin1 {
    fn latin1(self) -> Vec<u8>;
}

impl Latin1 for Vec<u8> {
    fn latin1(self) -> Vec<u8> {
        self.into_iter()
            .map(|b| if b == 1 { 0xE9 } else { b })
            .collect()
    }
}

fn bad_numbers(cases: &mut Vec<Case>) {
    let triangle =
        |v: [&str; 3]| format!("v 0 0 0\nv {} {} {}\nv 0 1 0\nf 1 2 3\n", v[0], v[1], v[2]);
    // Assimp's number parser reads `nan` and `inf` but not every spelling (`NaN` is its own
    // business): those must be an error, the others just must not panic.
    for (label, v, must_fail) in [
        ("nan", ["nan", "0", "0"], true),
        ("NaN", ["1", "NaN", "0"], false),
        ("inf", ["inf", "0", "0"], true),
        ("-inf", ["0", "0", "-inf"], true),
        ("1e39 (beyond f32)", ["1e39", "0", "0"], false),
    ] {
        let case = Case::new(format!("obj with a {label} coordinate"), "obj", triangle(v));
        cases.push(if must_fail {
            case.expect(Expect::Err(is_non_finite))
        } else {
            case
        });
    }
    cases.push(
        Case::new(
            "obj with 1e38 coordinates",
            "obj",
            "v -1e38 -1e38 -1e38\nv 1e38 -1e38 1e38\nv 0 1e38 0\nf 1 2 3\n",
        )
        .expect(Expect::Ok),
    );
    cases.push(Case::new(
        "obj with a nan normal and uv",
        "obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt nan 0\nvn 0 0 inf\nf 1/1/1 2/1/1 3/1/1\n",
    ));

    let ply = String::from_utf8(ply_ascii()).unwrap_or_else(|e| panic!("{e}"));
    for bad in ["nan", "inf", "1e38", "-1e39"] {
        cases.push(Case::new(
            format!("ascii ply with a {bad} coordinate"),
            "ply",
            ply.replacen("\n1 0 0\n", &format!("\n1 {bad} 0\n"), 1),
        ));
    }
    for (label, value) in [
        ("nan", f32::NAN),
        ("inf", f32::INFINITY),
        ("1e38", 1e38),
        ("max", f32::MAX),
    ] {
        let mut positions = CUBE_POSITIONS;
        positions[3][1] = value;
        let mut b = ply_header("binary_little_endian", 8, 12).into_bytes();
        b.extend(ply_binary_body(&positions, &cube_triangles_i32()));
        cases.push(Case::new(
            format!("binary ply with a {label} coordinate"),
            "ply",
            b,
        ));
        let mut t = cube_corners();
        t[5][1][2] = value;
        cases.push(Case::new(
            format!("binary stl with a {label} coordinate"),
            "stl",
            stl_binary_of(t.len() as u32, &t),
        ));
    }
    let mut t = cube_corners();
    t[0][0][0] = f32::NAN;
    let ascii = String::from_utf8(stl_ascii_of(b"nan", &t)).unwrap_or_else(|e| panic!("{e}"));
    cases.push(Case::new("ascii stl with a nan coordinate", "stl", ascii));
    let mut lines = cube_position_lines();
    lines[2] = "nan inf -inf".to_owned();
    cases.push(Case::new(
        "off with nan and inf coordinates",
        "off",
        off_of("8 1 0", &lines, &["3 0 1 2"]),
    ));
    lines[2] = "1e38 -1e38 1e38".to_owned();
    cases.push(Case::new(
        "off with 1e38 coordinates",
        "off",
        off_of("8 1 0", &lines, &["3 0 1 2"]),
    ));
}

fn bad_indices(cases: &mut Vec<Case>) {
    let verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    for face in [
        "f 1 2 9",
        "f 1 2 4000000000",
        "f -1 -2 -9",
        "f 0 1 2",
        "f 1 2",
        "f 1/9/9 2/9/9 3/9/9",
        "f 1//-7 2//1 3//1",
        "f 1 2 3\nf 2 3 99",
        "f 1 2 3\nf",
        "f 1 2 3\nf 1",
    ] {
        cases.push(Case::new(
            format!("obj with `{}`", face.replace('\n', "; ")),
            "obj",
            format!("{verts}{face}\n"),
        ));
    }
    let ply_faces = |faces: &str| {
        let mut s = ply_header("ascii", 8, faces.lines().count() as u64);
        for p in cube_position_lines() {
            s.push_str(&p);
            s.push('\n');
        }
        s.push_str(faces);
        s
    };
    for faces in [
        "3 0 1 99\n",
        "3 0 1 -1\n",
        "3 0 1 2147483647\n",
        "3 0 1 2\n3 0 1 8\n",
        "255 0 1 2\n",
        "0\n",
        "1 0\n",
    ] {
        cases.push(Case::new(
            format!(
                "ascii ply with faces `{}`",
                faces.trim().replace('\n', "; ")
            ),
            "ply",
            ply_faces(faces),
        ));
    }
    // The zero-length face follows a good one, so the walk gets to it.
    let mut zero = ply_header("binary_little_endian", 8, 2).into_bytes();
    zero.extend(ply_binary_body(&CUBE_POSITIONS, &[[0, 1, 2]]));
    zero.push(0);
    cases.push(Case::new(
        "binary ply with a face of no corners",
        "ply",
        zero,
    ));
    for t in [[0, 1, 99], [0, 1, -1], [0, i32::MAX, i32::MIN]] {
        let mut b = ply_header("binary_little_endian", 8, 1).into_bytes();
        b.extend(ply_binary_body(&CUBE_POSITIONS, &[t]));
        cases.push(Case::new(
            format!("binary ply with the face {t:?}"),
            "ply",
            b,
        ));
    }
    let lines = cube_position_lines();
    for face in [
        "3 0 1 99",
        "3 0 1 -1",
        "3 0 1",
        "4 0 1 2 3 4 5",
        "-3 0 1 2",
        "0",
        "1 0",
        "2 0 1",
    ] {
        cases.push(Case::new(
            format!("off with the face `{face}`"),
            "off",
            off_of("8 1 0", &lines, &[face]),
        ));
    }
}

fn huge_counts(cases: &mut Vec<Case>) {
    let mut ascii = ply_header("ascii", 8, 1_000_000);
    for p in cube_position_lines() {
        ascii.push_str(&p);
        ascii.push('\n');
    }
    cases.push(Case::new(
        "ascii ply claiming 1000000 faces with none",
        "ply",
        ascii,
    ));
    let mut binary = ply_header("binary_little_endian", 8, 1_000_000).into_bytes();
    binary.extend(ply_binary_body(&CUBE_POSITIONS, &[]));
    cases.push(Case::new(
        "binary ply claiming 1000000 faces with none",
        "ply",
        binary,
    ));
    for format in ["ascii", "binary_little_endian"] {
        cases.push(Case::new(
            format!("{format} ply claiming 1000000 vertices with none"),
            "ply",
            ply_header(format, 1_000_000, 1_000_000),
        ));
    }
    let lines = cube_position_lines();
    cases.push(Case::new(
        "off claiming 1000000 faces with none",
        "off",
        off_of("8 1000000 0", &lines, &[]),
    ));
    cases.push(Case::new(
        "off claiming 1000000 vertices and faces with none",
        "off",
        off_of("1000000 1000000 0", &[], &[]),
    ));
    cases.push(Case::new(
        "off with negative counts",
        "off",
        off_of("-8 -12 0", &lines, &[]),
    ));
    for count in [1_000_000, u32::MAX] {
        cases.push(Case::new(
            format!("binary stl claiming {count} triangles with none"),
            "stl",
            stl_binary_of(count, &[]),
        ));
        let t = cube_corners();
        cases.push(Case::new(
            format!("binary stl claiming {count} triangles with 12"),
            "stl",
            stl_binary_of(count, &t),
        ));
    }
    cases.push(Case::new(
        "obj with faces and no vertices",
        "obj",
        "f 1 2 3\nf 4 5 6\n",
    ));
}

fn empty_files(cases: &mut Vec<Case>) {
    for ext in ["obj", "ply", "stl", "off"] {
        cases.push(
            Case::new(format!("empty .{ext}"), ext, Vec::new()).expect(Expect::Err(is_empty)),
        );
    }
    // An empty material file leaves the OBJ a model without materials of its own.
    cases.push(Case::new("empty .mtl", "mtl", Vec::new()).expect(Expect::Ok));
}

fn corpus() -> Vec<Case> {
    let mut cases = Vec::new();
    for (label, ext, bytes) in bases() {
        cases.push(Case::new(format!("valid {label}"), ext, bytes).expect(Expect::Ok));
    }
    truncations(&mut cases);
    random_files(&mut cases);
    non_utf8_names(&mut cases);
    bad_numbers(&mut cases);
    bad_indices(&mut cases);
    huge_counts(&mut cases);
    empty_files(&mut cases);
    cases
}

#[test]
fn no_file_of_the_corpus_panics_or_hangs() {
    let started = Instant::now();
    let cases = corpus();
    let mut outcomes = std::collections::BTreeMap::<String, usize>::new();
    for case in &cases {
        let outcome = run_case(case);
        if std::env::var_os("IRG_CORPUS_VERBOSE").is_some() {
            eprintln!("{outcome:>16}  {}", case.what);
        }
        *outcomes.entry(outcome).or_default() += 1;
    }
    eprintln!(
        "corpus: {} files in {:.1?}: {outcomes:?}",
        cases.len(),
        started.elapsed()
    );
}

#[test]
fn a_folder_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    for name in ["plain", "looks-like.obj"] {
        let folder = dir.path().join(name);
        std::fs::create_dir(&folder).unwrap_or_else(|e| panic!("{e}"));
        let e = load_within(&folder, name)
            .err()
            .unwrap_or_else(|| panic!("the folder {name} loaded"));
        assert!(matches!(e, ImportError::Unreadable { .. }), "{e:?}");
        assert!(e.to_string().contains(name), "{e}");
    }
}

/// A texture file whose name is not UTF-8 really exists beside the material that names it.
#[cfg(unix)]
#[test]
fn a_latin1_texture_file_that_exists() {
    use std::ffi::OsString;
    use std::os::unix::ffi::OsStringExt;
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let name = OsString::from_vec(b"caf\xe9.png".to_vec());
    std::fs::write(dir.path().join(name), b"png").unwrap_or_else(|e| panic!("{e}"));
    let mtl = format!("{MTL}map_Ks caf\u{1}.png\n").into_bytes().latin1();
    std::fs::write(dir.path().join("m.mtl"), mtl).unwrap_or_else(|e| panic!("{e}"));
    let obj = dir.path().join("m.obj");
    std::fs::write(&obj, obj_text(true)).unwrap_or_else(|e| panic!("{e}"));
    check("latin-1 texture file that exists", &obj, Expect::Either);
}

// ---------------------------------------------------------------------------------------------
// Random corruptions.

#[derive(Debug, Clone)]
enum Corruption {
    Truncate(Index),
    Flip(Vec<(Index, u8)>),
    Splice(Index, Vec<u8>),
}

fn corruption() -> impl Strategy<Value = Corruption> {
    prop_oneof![
        any::<Index>().prop_map(Corruption::Truncate),
        prop::collection::vec((any::<Index>(), 1u8..=255), 1..8).prop_map(Corruption::Flip),
        (any::<Index>(), prop::collection::vec(any::<u8>(), 1..64))
            .prop_map(|(at, bytes)| Corruption::Splice(at, bytes)),
    ]
}

fn corrupt(bytes: &[u8], corruption: &Corruption) -> Vec<u8> {
    let mut out = bytes.to_vec();
    match corruption {
        Corruption::Truncate(at) => out.truncate(at.index(bytes.len())),
        Corruption::Flip(flips) => {
            for (at, mask) in flips {
                let i = at.index(out.len());
                out[i] ^= mask;
            }
        }
        Corruption::Splice(at, extra) => {
            let i = at.index(out.len());
            out.splice(i..i, extra.iter().copied());
        }
    }
    out
}

const EXTENSIONS: [&str; 5] = ["obj", "mtl", "ply", "stl", "off"];

/// Few cases, no regression files written into the source tree: the fixed corpus above is the
/// thorough part, this one looks where nobody thought to.
fn config(cases: u32) -> Config {
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn corrupted_valid_files_load_or_fail_cleanly(
        base in 0usize..7,
        corruption in corruption(),
    ) {
        let (label, ext, bytes) = bases().swap_remove(base);
        let case = Case::new(format!("{label} with {corruption:?}"), ext, corrupt(&bytes, &corruption));
        run_case(&case);
    }
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn random_bytes_load_or_fail_cleanly(
        ext in 0usize..EXTENSIONS.len(),
        bytes in prop::collection::vec(any::<u8>(), 0..2048),
    ) {
        let ext = EXTENSIONS[ext];
        let case = Case::new(format!("{} random bytes as .{ext}", bytes.len()), ext, bytes.clone());
        let expect = if bytes.is_empty() && ext != "mtl" { Expect::Err(is_empty) } else { Expect::Either };
        run_case(&case.expect(expect));
    }
}
