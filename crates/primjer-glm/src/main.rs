//! The binary only calls `cli_main()`: the computations live in lib.rs, where the tests reach them.
fn main() -> std::process::ExitCode {
    primjer_glm::cli_main()
}
