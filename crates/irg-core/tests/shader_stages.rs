//! A file linked into a stage its extension does not name (`ShaderStage::Fragment.file(..)`): one
//! GLSL function shared by two stages, as lab 8 shares its Phong model, and errors in it named by
//! that file's path and line.

use std::path::{Path, PathBuf};

use irg_core::assets::Assets;
use irg_core::gl::{GlError, GlObject, Shader, ShaderError, ShaderSource, ShaderStage};
use irg_core::glow::{self, HasContext};
use irg_core::testing::{self, EmptyFrame};

/// A full-screen triangle whose colour comes from `tint()`, declared here and defined elsewhere.
const VERT: &str = "#version 330 core
vec3 tint();
out vec3 v_color;
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1));
    v_color = tint();
    gl_Position = vec4(p, 0.0, 1.0);
}
";

/// Multiplies the interpolated colour by `tint()` again: the function is in both stages.
const FRAG: &str = "#version 330 core
vec3 tint();
in vec3 v_color;
out vec4 color;
void main() { color = vec4(v_color * tint(), 1.0); }
";

/// The shared function; its extension names no stage.
const SHARED: &str = "#version 330 core
uniform vec3 u_tint;
vec3 tint() { return u_tint; }
";

/// The shared function with an error on line 4.
const SHARED_BROKEN: &str = "#version 330 core
uniform vec3 u_tint;
vec3 tint() {
    return u_tint * undeclared_thing;
}
";

fn temp_root(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("irg-stages-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("shaders/t")).expect("temp dir is writable");
    dir
}

fn write(root: &Path, file: &str, text: &str) {
    std::fs::write(root.join("shaders").join(file), text).expect("temp dir is writable");
}

/// The program of the two stages, each with the shared file linked in.
const PROGRAM: [ShaderSource<'static>; 4] = [
    ShaderSource::file("t/a.vert"),
    ShaderStage::Vertex.file("t/shared.glsl"),
    ShaderSource::file("t/a.frag"),
    ShaderStage::Fragment.file("t/shared.glsl"),
];

#[test]
fn a_file_with_a_named_stage_links_into_that_stage_and_reports_its_own_errors() {
    let Some(run) = testing::run::<EmptyFrame>(Some((16, 16)), "") else {
        return;
    };
    let gl = run.ctx().gl_rc().clone();
    let root = temp_root("named");
    write(&root, "t/a.vert", VERT);
    write(&root, "t/a.frag", FRAG);
    write(&root, "t/shared.glsl", SHARED);
    let assets = Assets::with_root(&root);
    let shared_path = root.join("shaders/t/shared.glsl");

    // Linked into both stages, the one function gives the colour twice: 0.5 * 0.5 = 0.25.
    let shader = Shader::from_files(&gl, &assets, &PROGRAM).expect("the program links");
    assert!(shader.uses_file(&shared_path));
    // SAFETY: objects and state of the run's current context; the VAO is deleted below.
    let vao = unsafe {
        let vao = gl
            .create_vertex_array()
            .map_err(GlError::creating(GlObject::VertexArray))
            .expect("a vertex array");
        run.ctx().bind_screen();
        gl.disable(glow::DEPTH_TEST);
        shader.bind();
        shader.set_vec3("u_tint", irg_core::glam::Vec3::new(0.5, 1.0, 0.0));
        gl.bind_vertex_array(Some(vao));
        gl.draw_arrays(glow::TRIANGLES, 0, 3);
        vao
    };
    let image = run.screenshot();
    let [r, g, b, _] = image.get_pixel(8, 8).0;
    assert!(
        r.abs_diff(64) <= 1 && g == 255 && b == 0,
        "tint() squared, got {r} {g} {b}"
    );

    // Without a named stage the shared file's extension says nothing: the error says how to fix it.
    let err = Shader::from_files(&gl, &assets, &["t/a.vert", "t/a.frag", "t/shared.glsl"])
        .expect_err("a .glsl file without a stage is refused");
    let text = err.to_string();
    assert!(matches!(err, ShaderError::UnknownStage { .. }), "{text}");
    assert!(text.contains(&shared_path.display().to_string()), "{text}");

    // An error in the shared file names it and its own line, in whichever stage it failed first.
    write(&root, "t/shared.glsl", SHARED_BROKEN);
    let err = Shader::from_files(
        &gl,
        &assets,
        &[
            ShaderSource::file("t/a.vert"),
            ShaderSource::file("t/a.frag"),
            ShaderStage::Fragment.file("t/shared.glsl"),
        ],
    )
    .expect_err("the broken shared file does not compile");
    let text = err.to_string();
    match &err {
        ShaderError::Compile { file, .. } => assert_eq!(file, &shared_path.display().to_string()),
        other => panic!("expected a compile error, got {other}"),
    }
    assert!(
        text.contains(&format!("{}:4", shared_path.display())),
        "must name shared.glsl line 4: {text}"
    );
    assert!(!text.contains("a.frag"), "{text}");

    // The reload of the working program reads the shared file again, fails the same way and keeps
    // the program that worked.
    let good = shader.program();
    let err = shader
        .reload()
        .expect_err("the reload sees the broken file");
    assert!(
        err.to_string()
            .contains(&format!("{}:4", shared_path.display())),
        "{err}"
    );
    assert_eq!(shader.program(), good);
    write(&root, "t/shared.glsl", SHARED);
    shader.reload().expect("the repaired file links again");
    assert_ne!(shader.program(), good);

    // SAFETY: the VAO is ours and no longer bound for drawing.
    unsafe {
        gl.bind_vertex_array(None);
        gl.delete_vertex_array(vao);
    }
    assert_eq!(run.gl_errors(), 0);
    drop(run);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn plain_paths_still_take_the_stage_from_the_extension() {
    let Some(run) = testing::run::<EmptyFrame>(Some((16, 16)), "") else {
        return;
    };
    let root = temp_root("plain");
    write(
        &root,
        "t/b.vert",
        "#version 330 core\nvoid main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); }\n",
    );
    write(
        &root,
        "t/b.frag",
        "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n",
    );
    let assets = Assets::with_root(&root);
    let files: Vec<&str> = vec!["t/b.vert", "t/b.frag"];
    Shader::from_files(run.ctx().gl_rc(), &assets, &files).expect("a slice of &str links");
    Shader::from_files(run.ctx().gl_rc(), &assets, &["t/b.vert", "t/b.frag"])
        .expect("an array of &str links");
    drop(run);
    let _ = std::fs::remove_dir_all(&root);
}
