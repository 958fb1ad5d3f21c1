fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba8b::Vjezba8b>()
}
