fn main() -> std::process::ExitCode {
    irg_core::run::<primjer_opengl::PrimjerOpenGl>()
}
