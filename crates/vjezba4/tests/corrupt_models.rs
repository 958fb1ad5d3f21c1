//! Corrupt models in vjezba4: on the command line the program exits 1 with one line and no panic;
//! when key M switches onto one, the model shown stays.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use irg_core::{testing, Exercise, Input, Key};
use vjezba4::Vjezba4;

const TETRA: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

/// Models that made russimp panic, or assimp hang, before the import guarded against them.
fn corrupt_models(dir: &Path) -> Vec<PathBuf> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        path
    };
    vec![
        write(
            "latin1.obj",
            b"o caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        ),
        write("cut.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nprop"),
        write("nan.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
    ]
}

#[test]
fn a_corrupt_model_on_the_command_line_exits_1_without_a_panic() {
    if testing::skip_gl() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    for path in corrupt_models(tmp.path()) {
        let out = testing::output_within(
            Command::new(env!("CARGO_BIN_EXE_vjezba4"))
                .args(["--headless", "--frames", "1"])
                .arg(&path),
            Duration::from_secs(60),
            &format!("vjezba4 on {}", path.display()),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        if stderr.contains("needs OpenGL 3.3") {
            testing::fail_without_gl(&stderr);
        }
        assert_eq!(out.status.code(), Some(1), "{}: {stderr}", path.display());
        assert!(!stderr.contains("panicked"), "{stderr}");
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let errors: Vec<&str> = stderr.lines().filter(|l| l.contains("error")).collect();
        assert_eq!(errors.len(), 1, "{stderr}");
        assert!(errors[0].contains(&name), "{stderr}");
    }
}

#[test]
fn switching_onto_a_corrupt_model_keeps_the_one_shown() {
    let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let good = tmp.path().join("tetra.obj");
    std::fs::write(&good, TETRA).unwrap_or_else(|e| panic!("{e}"));
    let Some(mut run) = testing::run_with_model::<Vjezba4>(Some((200, 150)), Some(good), "") else {
        return;
    };
    let bad = corrupt_models(tmp.path());
    let exercise = run.exercise_mut();
    exercise.models.splice(1..1, bad.iter().cloned());
    let (triangles, bounds) = (exercise.mesh().triangle_count(), exercise.bounds);
    for index in 1..=bad.len() {
        let (exercise, ctx) = run.exercise_and_ctx();
        let normalised = exercise.normalised;
        exercise.show(ctx, index, normalised);
        let exercise = run.exercise();
        assert_eq!(exercise.current, 0, "{:?}", exercise.models);
        assert_eq!(exercise.model_name(), "tetra.obj");
        assert_eq!(exercise.mesh().triangle_count(), triangles);
        assert_eq!(exercise.bounds, bounds);
    }
    // Key M on the first corrupt model goes through the exercise's own input path.
    let (exercise, ctx) = run.exercise_and_ctx();
    exercise.input(ctx, &Input::KeyPress(Key::Char('m')));
    assert_eq!(run.exercise().model_name(), "tetra.obj");
    run.frame();
    assert_eq!(run.gl_errors(), 0);
}
