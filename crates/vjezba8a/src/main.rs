fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba8a::Vjezba8a>()
}
