//! Soak: each 3D lab for thousands of headless frames with every control it lists switched in
//! turn (`irg_core::testing::soak`): resident memory, the live GL objects and the GL error count
//! must stay flat. Ignored by default (minutes); `cargo xtask soak` runs the full 10,000 frames,
//! `.ci/run` a shorter run (`IRG_SOAK_FRAMES`, `IRG_SOAK_BASELINE`).

use irg_core::testing::soak;

/// Small, so the frames cost what the lab does, not the rasteriser's fill rate.
const SIZE: (u32, u32) = (160, 120);

#[test]
#[ignore = "soak: cargo xtask soak"]
fn primjer_opengl() {
    soak::<primjer_opengl::PrimjerOpenGl>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba3() {
    soak::<vjezba3::Vjezba3>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba4() {
    soak::<vjezba4::Vjezba4>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba5a() {
    soak::<vjezba5a::Vjezba5a>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba5b() {
    soak::<vjezba5b::Vjezba5b>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba6() {
    soak::<vjezba6::Vjezba6>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba7() {
    soak::<vjezba7::Vjezba7>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba8a() {
    soak::<vjezba8a::Vjezba8a>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba8b() {
    soak::<vjezba8b::Vjezba8b>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba8c() {
    soak::<vjezba8c::Vjezba8c>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba9() {
    soak::<vjezba9::Vjezba9>(SIZE, "");
}

#[test]
#[ignore = "soak: cargo xtask soak"]
fn vjezba10() {
    soak::<vjezba10::Vjezba10>(SIZE, "");
}
