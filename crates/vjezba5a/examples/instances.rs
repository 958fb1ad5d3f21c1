//! The performance check of issue 6: frame time of vjezba5a headless with 1,000 instances of the
//! robot head against 1 instance, measured in the same run at the same size.
//!
//! `cargo run -p vjezba5a --example instances [WIDTH HEIGHT FRAMES]`

use std::time::Instant;

use irg_core::app::HeadlessRun;
use irg_core::assets::Assets;
use irg_core::glam::Vec3;
use irg_core::glow::HasContext;
use irg_core::scene::Transform;
use vjezba5a::{scene::HEAD, Vjezba5a};

/// Mean milliseconds per frame over `frames` frames, each finished on the GPU (`glFinish`), after
/// a few frames of warm-up.
fn frame_ms(run: &mut HeadlessRun<Vjezba5a>, frames: u32) -> f64 {
    for _ in 0..3 {
        run.frame();
    }
    // SAFETY: waits for the current context.
    unsafe { run.ctx().gl().finish() };
    let start = Instant::now();
    for _ in 0..frames {
        run.frame();
        // SAFETY: as above.
        unsafe { run.ctx().gl().finish() };
    }
    start.elapsed().as_secs_f64() * 1000.0 / frames as f64
}

fn main() -> anyhow::Result<()> {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (w, h, frames) = match args[..] {
        [w, h, f] => (w, h, f),
        _ => (320, 240, 20),
    };
    let head = Assets::locate()?.resource(HEAD)?;
    let mut run = HeadlessRun::<Vjezba5a>::new(Some((w, h)), Some(&head))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    run.exercise_mut().scene.renderer.objects[1].visible = false;
    let one = frame_ms(&mut run, frames);

    let scene = &mut run.exercise_mut().scene;
    scene.renderer.objects[1].visible = true;
    // 998 more in a 10 x 10 x 10 grid behind the origin, each a fifth of the size.
    for k in 2..1000 {
        let (i, j, l) = ((k % 10) as f32, ((k / 10) % 10) as f32, (k / 100) as f32);
        let mut t = Transform::at(Vec3::new(i - 4.5, j - 4.5, -l - 2.0) * 0.6);
        t.set_scale(Vec3::splat(0.2));
        scene.add_instance(t);
    }
    let triangles = scene.mesh().triangle_count();
    let thousand = frame_ms(&mut run, frames);
    println!("vjezba5a headless {w}x{h}, robot head ({triangles} triangles), {frames} frames each, on {}",
        irg_core::gl::GlInfo::query(run.ctx().gl()).renderer);
    println!("    1 instance : {one:8.3} ms/frame");
    println!("1,000 instances: {thousand:8.3} ms/frame");
    println!("ratio          : {:8.1}x", thousand / one);
    Ok(())
}
