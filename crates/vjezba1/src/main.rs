fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba1::Vjezba1>()
}
