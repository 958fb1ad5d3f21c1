fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba4::Vjezba4>()
}
