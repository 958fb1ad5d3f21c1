fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba3::Vjezba3>()
}
