fn main() -> std::process::ExitCode {
    irg_core::run::<vjezba10::Vjezba10>()
}
