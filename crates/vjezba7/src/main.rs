fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba7::Vjezba7>()
}
