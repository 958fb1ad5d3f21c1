fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba9::Vjezba9>()
}
