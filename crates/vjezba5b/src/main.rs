fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba5b::Vjezba5b>()
}
