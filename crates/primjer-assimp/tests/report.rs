//! What primjer-assimp prints for the generated models, and how it fails.

use std::path::PathBuf;
use std::process::Command;

use irg_core::assets::import::load_model;
use irg_core::assets::workspace_root;
use primjer_assimp::{report, run, Args};

/// A file under `resources/` as a model's path is printed: made absolute, as `load_model` does
/// (which on Windows also turns the `/` of `glava/glava.obj` into `\\`).
fn resource(name: &str) -> PathBuf {
    let path = workspace_root().join("resources").join(name);
    std::path::absolute(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn kocka_lists_the_cube_of_the_manual() {
    let path = resource("kocka.obj");
    let text = report(&path).unwrap_or_else(|e| panic!("{e:#}"));
    assert!(text.contains("meshes: 1\n"), "{text}");
    assert!(text.contains("  vertices: 8\n"), "{text}");
    assert!(text.contains("  triangles: 12\n"), "{text}");
    assert!(text.contains("  normals: none in the file\n"), "{text}");
    assert!(text.contains("  first 10 polygons (of 12):\n"), "{text}");

    // The first face of the file is `f 1 3 2`: v1 (0,0,0), v3 (1,0,0), v2 (0,0,1). Assimp may
    // renumber vertices, so the indices printed are the import's, and they must name those corners.
    let model = load_model(&path).unwrap_or_else(|e| panic!("{e}"));
    let i = &model.meshes[0].indices[..3];
    let expected = format!(
        "    polygon 0: indices {} {} {}\n\
         \x20     corner 0: position [0, 0, 0]  uv -  normal -\n\
         \x20     corner 1: position [1, 0, 0]  uv -  normal -\n\
         \x20     corner 2: position [0, 0, 1]  uv -  normal -\n",
        i[0], i[1], i[2]
    );
    assert!(text.contains(&expected), "expected\n{expected}in\n{text}");
    assert!(text.contains("    polygon 9: indices"), "{text}");
    assert!(
        !text.contains("    polygon 10:"),
        "only ten polygons are listed:\n{text}"
    );
    assert!(
        text.contains("first 8 positions (of 8):\n    [0] [0, 0, 0]\n"),
        "{text}"
    );
}

#[test]
fn glava_is_the_default_and_finds_its_five_textures() {
    let text = run(&Args::default()).unwrap_or_else(|e| panic!("{e:#}"));
    // Assimp's OBJ reader puts its own DefaultMaterial first, so Body is not material 0.
    assert!(
        text.contains(&format!(
            "model: {}\n",
            resource("glava/glava.obj").display()
        )),
        "{text}"
    );
    assert!(text.contains("'Body':\n"), "{text}");
    assert!(text.contains("  ambient: [0.1, 0.1, 0.1]\n"), "{text}");
    assert!(
        text.contains("  diffuse: [0.5882, 0.4039, 0.1451]\n"),
        "{text}"
    );
    assert!(text.contains("  specular: [0.2, 0.2, 0.2]\n"), "{text}");
    assert!(text.contains("  shininess: 10.000002\n"), "{text}");
    assert!(text.contains("  emissive: [0, 0, 0]\n"), "{text}");
    assert!(text.contains("  textures: 5\n"), "{text}");
    for name in [
        "_Diffuse.png",
        "_Normal.png",
        "_Ao.png",
        "_Glossiness.png",
        "_Height.png",
    ] {
        let line = text
            .lines()
            .find(|l| l.contains(name))
            .unwrap_or_else(|| panic!("{name} is not listed:\n{text}"));
        // Resolved from `textures\\_Diffuse.png`: one separator, under the model's folder.
        let resolved = resource("glava").join("textures").join(name);
        assert!(line.contains(&resolved.display().to_string()), "{line}");
        assert!(line.contains("exists, loads: 512x512"), "{line}");
    }
    assert!(text.contains("  first 10 uvs (of "), "{text}");
    assert!(text.contains("  first 10 normals (of "), "{text}");
    assert!(text.contains("warnings: none"), "{text}");
}

/// A student's model under a user name with a space and non-ASCII letters (Windows:
/// `C:\Users\Ivana Horvat-Šimić\`): assimp opens it, its `.mtl` and all five textures.
#[test]
fn a_model_in_a_folder_with_spaces_and_non_ascii_letters_loads_with_its_textures() {
    let home = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let dir = home.path().join("Ivana Horvat-Šimić").join("lab 4 (glava)");
    std::fs::create_dir_all(dir.join("textures")).unwrap_or_else(|e| panic!("{e}"));
    let source = resource("glava");
    for name in ["glava.obj", "glava.mtl"] {
        std::fs::copy(source.join(name), dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let textures = std::fs::read_dir(source.join("textures")).unwrap_or_else(|e| panic!("{e}"));
    for entry in textures {
        let from = entry.unwrap_or_else(|e| panic!("{e}")).path();
        let to = dir
            .join("textures")
            .join(from.file_name().unwrap_or_default());
        std::fs::copy(&from, &to).unwrap_or_else(|e| panic!("{}: {e}", from.display()));
    }
    let text = report(&dir.join("glava.obj")).unwrap_or_else(|e| panic!("{e:#}"));
    assert!(
        text.contains(&format!("model: {}\n", dir.join("glava.obj").display())),
        "{text}"
    );
    assert!(text.contains("  textures: 5\n"), "{text}");
    assert_eq!(text.matches("exists, loads: 512x512").count(), 5, "{text}");
    assert!(text.contains("warnings: none"), "{text}");
}

#[test]
fn a_missing_model_is_an_error_naming_the_file() {
    // A fresh empty folder: the name surely does not exist there.
    let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let missing = dir.path().join("no-such-model.obj");
    let args = Args {
        model: Some(missing.clone()),
    };
    let e = run(&args)
        .err()
        .unwrap_or_else(|| panic!("a missing model loaded"));
    let message = format!("{e:#}");
    assert!(
        message.contains("not found") && message.contains(&missing.display().to_string()),
        "{message}"
    );
}

#[test]
fn the_binary_exits_with_1_and_says_why() {
    let tmp = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
    let dir = tmp.path();
    let malformed = dir.join("malformed.obj");
    std::fs::write(&malformed, "v 0 0 0\nv 1 0 0\nl 1 2\n").unwrap_or_else(|e| panic!("{e}"));
    for path in [dir.join("missing.obj"), malformed] {
        let out = Command::new(env!("CARGO_BIN_EXE_primjer-assimp"))
            .arg(&path)
            .output()
            .unwrap_or_else(|e| panic!("cannot start primjer-assimp: {e}"));
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{}: {stderr}", path.display());
        assert!(stderr.contains(&path.display().to_string()), "{stderr}");
        assert!(out.stdout.is_empty());
    }
    let ok = Command::new(env!("CARGO_BIN_EXE_primjer-assimp"))
        .arg(resource("kocka.obj"))
        .output()
        .unwrap_or_else(|e| panic!("cannot start primjer-assimp: {e}"));
    assert!(ok.status.success());
    assert!(String::from_utf8_lossy(&ok.stdout).contains("  triangles: 12\n"));
}
