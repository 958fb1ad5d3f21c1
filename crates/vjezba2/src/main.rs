fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba2::Vjezba2>()
}
