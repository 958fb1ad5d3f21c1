fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba5a::Vjezba5a>()
}
