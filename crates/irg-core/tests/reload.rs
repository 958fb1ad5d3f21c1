//! Hot reload through `Ctx::reload_shaders`, as a window's file watcher calls it: a broken edit
//! keeps the program that worked (and draws with it), a fixed edit is compiled and used, and only
//! programs that use the changed file are rebuilt.
//!
//! The shaders live in a temporary asset folder named by `IRG_ASSETS`; this file holds one test
//! so that no other test of the process sees the variable.

use std::path::Path;

use irg_core::app::{Ctx, Exercise};
use irg_core::gl::{GlError, GlObject, Shader};
use irg_core::glow::{self, HasContext};
use irg_core::testing;

const VERTEX: &str = "#version 330 core
void main() {
    // One triangle over the whole screen, from the vertex index alone.
    vec2 p = vec2((gl_VertexID & 1) * 4 - 1, (gl_VertexID & 2) * 2 - 1);
    gl_Position = vec4(p, 0.0, 1.0);
}
";

fn fragment(colour: &str) -> String {
    format!("#version 330 core\nout vec4 colour;\nvoid main() {{\n    colour = vec4({colour}, 1.0);\n}}\n")
}

/// Draws the screen in the colour its fragment shader says.
struct Flat {
    shader: Shader,
    vao: glow::VertexArray,
}

impl Exercise for Flat {
    const TITLE: &'static str = "reload";
    const SIZE: (u32, u32) = (16, 16);

    fn new(ctx: &mut Ctx) -> anyhow::Result<Self> {
        let shader = ctx.load_shader(&["reload/flat.vert", "reload/flat.frag"])?;
        // SAFETY: a VAO on the current context; core profile needs one bound to draw.
        let vao = unsafe { ctx.gl().create_vertex_array() }
            .map_err(GlError::creating(GlObject::VertexArray))?;
        Ok(Flat { shader, vao })
    }

    fn render(&mut self, ctx: &mut Ctx) {
        self.shader.bind();
        // SAFETY: draws with this exercise's own program and VAO.
        unsafe {
            ctx.gl().bind_vertex_array(Some(self.vao));
            ctx.gl().draw_arrays(glow::TRIANGLES, 0, 3);
            ctx.gl().bind_vertex_array(None);
        }
    }
}

fn write(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

#[test]
fn a_broken_edit_keeps_the_old_program_and_a_fixed_one_is_used() {
    let assets = tempfile::tempdir().expect("temporary folder");
    let dir = assets.path().join("shaders").join("reload");
    std::fs::create_dir_all(&dir).expect("shader folder");
    let (vert, frag) = (dir.join("flat.vert"), dir.join("flat.frag"));
    write(&vert, VERTEX);
    write(&frag, &fragment("1.0, 0.0, 0.0"));
    std::env::set_var(irg_core::assets::ASSETS_ENV, assets.path());

    let Some(mut run) = testing::run::<Flat>(None, "") else {
        return;
    };
    assert_eq!(
        run.pixel(8, 8),
        [255, 0, 0, 255],
        "the first program draws red"
    );
    let first = run.exercise().shader.program();

    // A file of no program of this run rebuilds nothing.
    let unrelated = dir.join("other.frag");
    write(&unrelated, &fragment("0.0, 0.0, 1.0"));
    assert_eq!(run.ctx_mut().reload_shaders(&[unrelated]), 0);

    write(
        &frag,
        "#version 330 core\nout vec4 colour;\nvoid main() { colour = vec4(0.0, 1.0, 0.0, 1.0) }\n",
    );
    assert_eq!(
        run.ctx_mut().reload_shaders(std::slice::from_ref(&frag)),
        0,
        "a broken edit rebuilds nothing"
    );
    run.frame();
    assert_eq!(
        run.pixel(8, 8),
        [255, 0, 0, 255],
        "the old program still draws"
    );
    assert_eq!(run.exercise().shader.program(), first);

    write(&frag, &fragment("0.0, 1.0, 0.0"));
    // The watcher may report the path in another spelling of the same file.
    let spelled = dir.join("..").join("reload").join("flat.frag");
    assert_eq!(
        run.ctx_mut().reload_shaders(&[spelled]),
        1,
        "the fixed edit is rebuilt"
    );
    run.frame();
    assert_eq!(
        run.pixel(8, 8),
        [0, 255, 0, 255],
        "the new program draws green"
    );
    assert_ne!(run.exercise().shader.program(), first);
    assert_eq!(run.gl_errors(), 0);

    // Part of this test, not a second one, because both need IRG_ASSETS for the whole process.
    fifty_edits_in_a_row_keep_the_last_good_program_and_leak_none(&mut run, &frag);
}

/// A student saving over and over, every other save broken: each broken one keeps the last good
/// program drawing, each good one replaces it, and the replaced and failed programs are deleted.
fn fifty_edits_in_a_row_keep_the_last_good_program_and_leak_none(
    run: &mut testing::TestRun<Flat>,
    frag: &Path,
) {
    let before = run.live_gl_objects();
    let colours = [
        ("1.0, 0.0, 0.0", [255, 0, 0, 255]),
        ("0.0, 0.0, 1.0", [0, 0, 255, 255]),
        ("1.0, 1.0, 0.0", [255, 255, 0, 255]),
    ];
    let mut drawn = run.pixel(8, 8);
    for edit in 0..50 {
        let (text, colour) = colours[edit / 2 % colours.len()];
        let broken = edit % 2 == 1;
        if broken {
            write(
                frag,
                &format!("#version 330 core\nout vec4 colour;\nvoid main() {{ colour = vec4({text}, 1.0) }}\n"),
            );
        } else {
            write(frag, &fragment(text));
        }
        let rebuilt = run.ctx_mut().reload_shaders(&[frag.to_path_buf()]);
        assert_eq!(
            rebuilt,
            usize::from(!broken),
            "edit {edit} (broken: {broken})"
        );
        run.frame();
        if !broken {
            drawn = colour;
        }
        assert_eq!(
            run.pixel(8, 8),
            drawn,
            "after edit {edit} (broken: {broken})"
        );
    }
    let after = run.live_gl_objects();
    assert_eq!(
        after.programs, before.programs,
        "programs leaked over 50 edits: {before} before, {after} after"
    );
    assert_eq!(
        after, before,
        "GL objects leaked over 50 edits: {before} before, {after} after"
    );
    assert_eq!(run.gl_errors(), 0);
}
