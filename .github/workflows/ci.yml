# CI on GitHub: the full .ci/run on Ubuntu, and on Windows and macOS what a student does there
# (README.md, "Prerequisites"): build every binary, run the tests, and check that a `cargo xtask dist`
# folder runs from a folder whose name has spaces and non-ASCII letters. .ci/run checks this file
# with actionlint.
name: CI

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

concurrency:
  group: ci-${{ github.ref }}
  cancel-in-progress: true

env:
  CARGO_TERM_COLOR: always
  # Incremental caches only cost disk and time on a one-off build (as in .ci/run).
  CARGO_INCREMENTAL: 0

jobs:
  ubuntu:
    name: Ubuntu (apt packages, Mesa, the full .ci/run)
    runs-on: ubuntu-24.04
    timeout-minutes: 180
    steps:
      - uses: actions/checkout@v5
      - name: Rust (stable; the workspace needs 1.91 or newer)
        run: |
          rustup update stable --no-self-update
          rustup default stable
          rustup component add rustfmt clippy
      # .ci/run installs the README's apt line, Mesa and Xvfb, and its fresh-system check builds a
      # Debian root filesystem and mounts the toolchain into it: that needs root. -E keeps
      # CARGO_HOME and RUSTUP_HOME, so root uses the runner's toolchain.
      - name: .ci/run
        run: sudo -E env "PATH=$PATH" .ci/run

  windows:
    name: Windows (MSVC)
    runs-on: windows-latest
    timeout-minutes: 120
    defaults:
      run:
        shell: pwsh
        # The checkout sits where a student's might: under a user name with a space and non-ASCII
        # letters, so every build script, CARGO_MANIFEST_DIR and asset path meets one.
        working-directory: Ivana Horvat-Šimić/irglab-rs
    steps:
      - uses: actions/checkout@v5
        with:
          path: Ivana Horvat-Šimić/irglab-rs
      # bindgen (russimp-sys's build script) needs libclang: the runner has LLVM, as a student gets it
      # with `winget install LLVM.LLVM`.
      - name: Rust (stable, MSVC)
        run: |
          rustup update stable --no-self-update
          rustup default stable
      - name: Build every binary
        run: cargo build --workspace --all-targets --locked
      # A runner without a GPU has only Windows' OpenGL 1.1: then the GL tests are skipped, with a
      # warning on the run's page, and every other test runs.
      - name: Test (GL tests where the runner has OpenGL 3.3)
        run: |
          cargo xtask doctor
          cargo run -q -p primjer-opengl -- --headless --frames 1
          if ($LASTEXITCODE -ne 0) {
            Write-Output "::warning::no headless OpenGL 3.3 on this runner (the lines above say why): GL tests skipped with IRG_SKIP_GL=1"
            $env:IRG_SKIP_GL = '1'
          }
          cargo test --workspace --locked
          if ($LASTEXITCODE -ne 0) { exit 1 }
      - name: cargo xtask dist, run from another folder
        run: |
          cargo xtask dist primjer-assimp
          if ($LASTEXITCODE -ne 0) { exit 1 }
          if (-not (Test-Path dist/primjer-assimp/assimp.dll)) { Write-Error "dist has no assimp.dll"; exit 1 }
          $lab = Join-Path $env:RUNNER_TEMP 'Ivana Horvat-Šimić\lab 4'
          New-Item -ItemType Directory -Force $lab | Out-Null
          Copy-Item -Recurse dist/primjer-assimp/* $lab
          Set-Location $env:RUNNER_TEMP
          # Outside cargo nothing puts russimp-sys's download on PATH: this finds assimp.dll
          # beside the binary or fails. The default model comes from resources/ beside it.
          & "$lab\primjer-assimp.exe"
          if ($LASTEXITCODE -ne 0) { exit 1 }
          & "$lab\primjer-assimp.exe" "$lab\resources\kocka.obj"
          if ($LASTEXITCODE -ne 0) { exit 1 }

  macos:
    # russimp-sys publishes its prebuilt assimp for x86_64 Macs only, so on Apple Silicon (this
    # runner, and most students' Macs) the labs are built for x86_64 and run under Rosetta 2.
    name: macOS (Apple Silicon, x86_64 toolchain under Rosetta 2)
    runs-on: macos-latest
    timeout-minutes: 120
    defaults:
      run:
        working-directory: Ivana Horvat-Šimić/irglab-rs
    steps:
      - uses: actions/checkout@v5
        with:
          path: Ivana Horvat-Šimić/irglab-rs
      - name: Rosetta 2 and the x86_64 toolchain (README, macOS)
        run: |
          sudo softwareupdate --install-rosetta --agree-to-license
          rustup toolchain install stable-x86_64-apple-darwin --profile minimal --force-non-host --no-self-update
          rustup override set stable-x86_64-apple-darwin
          rustc -vV | grep '^host: x86_64-apple-darwin$'
      - name: Build every binary
        run: cargo build --workspace --all-targets --locked
      # Headless runs and GL tests go through CGL (no window). A runner whose virtual GPU offers no
      # OpenGL 3.3 skips the GL tests, with a warning on the run's page; every other test runs.
      - name: Test (GL tests through CGL where the runner has OpenGL 3.3)
        run: |
          cargo xtask doctor
          if ! cargo run -q -p primjer-opengl -- --headless --frames 1; then
            echo "::warning::no headless OpenGL 3.3 through CGL on this runner (the lines above say why): GL tests skipped with IRG_SKIP_GL=1"
            export IRG_SKIP_GL=1
          fi
          cargo test --workspace --locked
      - name: cargo xtask dist, run from another folder
        run: |
          cargo xtask dist primjer-assimp
          lab="$RUNNER_TEMP/Ivana Horvat-Šimić/lab 4"
          mkdir -p "$lab"
          cp -R dist/primjer-assimp/. "$lab/"
          ls "$lab"
          otool -L "$lab/primjer-assimp"
          cd "$RUNNER_TEMP"
          # Outside cargo no DYLD_FALLBACK_LIBRARY_PATH points at russimp-sys's download: this
          # finds libassimp beside the binary (rpath @executable_path) or fails.
          "$lab/primjer-assimp"
          "$lab/primjer-assimp" "$lab/resources/kocka.obj"
          # The same folder without the library must fail, or the run above proves nothing.
          bare="$RUNNER_TEMP/without-assimp"
          cp -R "$lab" "$bare"
          rm "$bare"/libassimp*.dylib
          if "$bare/primjer-assimp" >/dev/null 2>&1; then
            echo "primjer-assimp ran without libassimp beside it: the check above proves nothing"
            exit 1
          fi
