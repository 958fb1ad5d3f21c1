fn main() -> std::process::ExitCode {
    primjer_glm::cli_main()
}
