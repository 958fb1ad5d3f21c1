//! Runs `Vjezba1` in a window or headless; the lab is in lib.rs, where the tests drive it.
fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba1::Vjezba1>()
}
