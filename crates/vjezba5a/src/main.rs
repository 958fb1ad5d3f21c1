//! Runs `Vjezba5a` in a window or headless; the lab is in lib.rs, where the tests drive it.
fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba5a::Vjezba5a>()
}
