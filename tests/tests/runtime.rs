//! The runtime as every exercise sees it: screenshots, shader errors and reloads, GL errors.

use irg_core::app::{Ctx, Exercise, HeadlessRun, Input, Key, Step};
use irg_core::assets::Assets;
use irg_core::gl::{Shader, ShaderError};
use irg_core::glow::{self, HasContext};
use irg_core::testing;

/// Paints the top-left quarter red (with a scissored clear) on black, and counts its inputs.
struct Corner {
    keys: Vec<Key>,
    resized: Option<(u32, u32)>,
}

impl Exercise for Corner {
    const TITLE: &'static str = "corner";
    const SIZE: (u32, u32) = (64, 48);

    fn new(_ctx: &mut Ctx) -> anyhow::Result<Self> {
        Ok(Corner {
            keys: Vec::new(),
            resized: None,
        })
    }

    fn input(&mut self, _ctx: &mut Ctx, event: &Input) {
        match event {
            Input::KeyPress(k) => self.keys.push(*k),
            Input::Resized { width, height } => self.resized = Some((*width, *height)),
            _ => {}
        }
    }

    fn render(&mut self, ctx: &mut Ctx) {
        let (w, h) = ctx.size();
        let gl = ctx.gl();
        // SAFETY: plain state and clears on the current context.
        unsafe {
            gl.clear_color(0.0, 0.0, 0.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            gl.enable(glow::SCISSOR_TEST);
            // GL's origin is bottom-left: the top-left quarter starts at y = h/2.
            gl.scissor(0, (h / 2) as i32, (w / 2) as i32, (h / 2) as i32);
            gl.clear_color(1.0, 0.0, 0.0, 1.0);
            gl.clear(glow::COLOR_BUFFER_BIT);
            gl.disable(glow::SCISSOR_TEST);
        }
    }
}

/// A fresh temporary asset root holding `shaders/t/`, removed when dropped (also on panic).
fn temp_root(name: &str) -> tempfile::TempDir {
    let dir = tempfile::Builder::new()
        .prefix(&format!("irg-runtime-{name}-"))
        .tempdir()
        .unwrap();
    std::fs::create_dir_all(dir.path().join("shaders/t")).unwrap();
    dir
}

#[test]
fn screenshots_are_right_side_up() {
    let Some(mut run) = testing::run::<Corner>(None, "") else {
        return;
    };
    assert_eq!(run.pixel(2, 2), [255, 0, 0, 255], "top-left must be red");
    assert_eq!(
        run.pixel(60, 44),
        [0, 0, 0, 255],
        "bottom-right must be black"
    );
    // The PNG a script writes is the same picture.
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("corner.png");
    run.apply(&Step::Screenshot(png.clone())).unwrap();
    let file = image::open(&png).unwrap().to_rgba8();
    assert_eq!(file.get_pixel(2, 2).0, [255, 0, 0, 255]);
    assert_eq!(file.get_pixel(60, 44).0, [0, 0, 0, 255]);
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn scripts_reach_the_exercise_and_resize_the_target() {
    let Some(run) = testing::run::<Corner>(None, "key a; key f1; down w; resize 100 20; frames 2")
    else {
        return;
    };
    assert_eq!(
        run.exercise().keys,
        vec![Key::Char('a'), Key::F(1), Key::Char('w')]
    );
    assert_eq!(run.exercise().resized, Some((100, 20)));
    assert!(run.ctx().is_key_down(Key::Char('w')));
    assert_eq!(run.image.dimensions(), (100, 20));
    assert_eq!(run.pixel(1, 1), [255, 0, 0, 255]);
    assert_eq!(run.pixel(99, 19), [0, 0, 0, 255]);
    // 2 frames from the script and 1 from the helper, each 1/60 s.
    assert!((run.ctx().time() - 3.0 / 60.0).abs() < 1e-6);
}

const VERT: &str = "#version 330 core\nlayout(location = 0) in vec3 p;\nvoid main() { gl_Position = vec4(p, 1.0); }\n";
const FRAG_OK: &str = "#version 330 core\nout vec4 c;\nuniform vec3 u_color;\nvoid main() { c = vec4(u_color, 1.0); }\n";
const FRAG_BROKEN: &str =
    "#version 330 core\nout vec4 c;\n\nvoid main() {\n    c = vec4(undeclared_thing, 1.0);\n}\n";

#[test]
fn shader_errors_name_the_file_and_the_line_and_reload_keeps_the_last_good_program() {
    let Some(run) = testing::run::<Corner>(None, "") else {
        return;
    };
    let gl = run.ctx().gl_rc().clone();
    let root_dir = temp_root("shader");
    let root = root_dir.path();
    std::fs::write(root.join("shaders/t/a.vert"), VERT).unwrap();
    std::fs::write(root.join("shaders/t/bad.frag"), FRAG_BROKEN).unwrap();
    std::fs::write(root.join("shaders/t/a.frag"), FRAG_OK).unwrap();
    let assets = Assets::with_root(root);

    let err = Shader::from_files(&gl, &assets, &["t/a.vert", "t/bad.frag"]).unwrap_err();
    let text = err.to_string();
    let file = root.join("shaders/t/bad.frag").display().to_string();
    assert!(matches!(err, ShaderError::Compile { .. }), "{text}");
    assert!(
        text.contains(&format!("{file}:5")),
        "must name bad.frag line 5: {text}"
    );

    let shader = Shader::from_files(&gl, &assets, &["t/a.vert", "t/a.frag"]).unwrap();
    let good = shader.program();
    std::fs::write(root.join("shaders/t/a.frag"), FRAG_BROKEN).unwrap();
    let err = shader.reload().unwrap_err().to_string();
    assert!(err.contains(":5"), "{err}");
    assert_eq!(
        shader.program(),
        good,
        "a failed reload must keep the last good program"
    );
    assert!(
        shader.location("u_color").is_some(),
        "the old program still works"
    );
    std::fs::write(root.join("shaders/t/a.frag"), FRAG_OK).unwrap();
    shader.reload().unwrap();
    assert_ne!(shader.program(), good);
    assert!(shader.uses_file(&root.join("shaders/t/a.frag")));
    assert_eq!(run.gl_errors(), 0);
}

#[test]
fn missing_shader_lists_the_paths_tried() {
    let Some(run) = testing::run::<Corner>(None, "") else {
        return;
    };
    let root_dir = temp_root("missing");
    let root = root_dir.path();
    let err = Shader::from_files(
        run.ctx().gl_rc(),
        &Assets::with_root(root),
        &["t/none.vert"],
    )
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains(&root.join("shaders/t/none.vert").display().to_string()),
        "{text}"
    );
}

#[test]
fn linked_stages_must_agree() {
    let Some(run) = testing::run::<Corner>(None, "") else {
        return;
    };
    let vert = "#version 330 core\nout vec3 shared_value;\nvoid main() { shared_value = vec3(1.0); gl_Position = vec4(0.0); }\n";
    let frag_needs_input = "#version 330 core\nin vec4 shared_value;\nout vec4 c;\nvoid main() { c = shared_value; }\n";
    let err = Shader::from_sources(
        run.ctx().gl_rc(),
        &[
            (irg_core::gl::ShaderStage::Vertex, "v", vert),
            (irg_core::gl::ShaderStage::Fragment, "f", frag_needs_input),
        ],
    )
    .unwrap_err();
    assert!(matches!(err, ShaderError::Link { .. }), "{err}");
}

/// An exercise whose set-up fails, as one with a missing model would.
struct Broken;

impl Exercise for Broken {
    const TITLE: &'static str = "broken";
    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        ctx.load_shader(&["no-such-exercise/none.vert", "no-such-exercise/none.frag"])?;
        Ok(Broken)
    }
    fn render(&mut self, _ctx: &mut Ctx) {}
}

#[test]
fn a_failing_exercise_is_an_error_not_a_panic() {
    if testing::skip_gl() {
        return;
    }
    match HeadlessRun::<Broken>::new(None, None) {
        Err(irg_core::app::StartError::Exercise(e)) => {
            assert!(e.to_string().contains("none.vert"), "{e}")
        }
        Err(e @ irg_core::app::StartError::NoOpenGl { .. }) => testing::fail_without_gl(&e),
        Err(e) => panic!("the wrong error: {e}"),
        Ok(_) => panic!("must fail"),
    }
}

#[test]
fn gl_errors_are_counted() {
    let Some(run) = testing::run::<Corner>(None, "") else {
        return;
    };
    assert_eq!(run.gl_errors(), 0);
    // SAFETY: a deliberately invalid enum; GL reports it and changes nothing.
    unsafe { run.ctx().gl().enable(0xFFFF) };
    let mut run = run;
    // The invalid enum above is the point of the test; the drop check must not fail it.
    run.expect_gl_errors();
    run.script("frames 1");
    assert!(run.gl_errors() > 0, "an invalid enum must be counted");
}
