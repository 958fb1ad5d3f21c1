//! The binary on model files that broke the importer: one line on stderr naming the file, exit
//! code 1, and no panic message (russimp panics on names that are not UTF-8; assimp 5.2 hangs or
//! crashes on truncated PLY headers and on texture lines before `newmtl`).

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use irg_core::testing;

/// One corrupt model per way the importer used to fail; the extra files sit beside it.
fn corrupt_models(dir: &Path) -> Vec<(&'static str, std::path::PathBuf)> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        path
    };
    let triangle = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let mut latin1 = b"o caf\xe9\n".to_vec();
    latin1.extend_from_slice(triangle);
    write("m.mtl", b"map_Kd tex.png\nnewmtl A\n");
    let mut uses_mtl = b"mtllib m.mtl\nusemtl A\n".to_vec();
    uses_mtl.extend_from_slice(triangle);
    vec![
        ("latin-1 object name", write("latin1.obj", &latin1)),
        (
            "ply header cut short",
            write(
                "cut.ply",
                b"ply\nformat binary_little_endian 1.0\nelement vert",
            ),
        ),
        (
            "ply claiming a million faces",
            write(
                "million.ply",
                b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
                  property float z\nelement face 1000000\nproperty list uchar int vertex_indices\n\
                  end_header\n0 0 0\n1 0 0\n0 1 0\n",
            ),
        ),
        ("texture before newmtl", write("uses_mtl.obj", &uses_mtl)),
        (
            "nan vertex",
            write("nan.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        ),
    ]
}

#[test]
fn corrupt_models_exit_1_with_one_line_and_no_panic() {
    let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    for (what, path) in corrupt_models(tmp.path()) {
        let out = testing::output_within(
            Command::new(env!("CARGO_BIN_EXE_primjer-assimp"))
                .arg(&path)
                .env("RUST_BACKTRACE", "1"),
            Duration::from_secs(20),
            &format!("primjer-assimp on {what}"),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{what}: {stderr}");
        assert!(!stderr.contains("panicked"), "{what}: {stderr}");
        assert!(!stderr.contains("backtrace"), "{what}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{what}: {stderr}");
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        assert!(stderr.contains(&name), "{what}: {stderr}");
        assert!(out.stdout.is_empty(), "{what}");
    }
}
