fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba8c::Vjezba8c>()
}
