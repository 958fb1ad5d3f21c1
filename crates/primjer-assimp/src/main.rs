fn main() -> std::process::ExitCode {
    primjer_assimp::cli()
}
