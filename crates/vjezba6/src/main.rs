fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba6::Vjezba6>()
}
