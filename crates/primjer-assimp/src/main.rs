//! The binary only calls `cli()`: the report lives in lib.rs, where the tests reach it.
fn main() -> std::process::ExitCode {
    primjer_assimp::cli()
}
