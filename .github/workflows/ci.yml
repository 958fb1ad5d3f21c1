# CI on GitHub: the full .ci/run on Ubuntu, and on Windows and macOS what a student does there
# (README.md, "Prerequisites"): build every binary, run the tests, and check that a `cargo xtask dist`
# folder runs from a folder whose name has spaces and non-ASCII letters. macOS twice: an Apple
# Silicon Mac's native build, and the README's Rosetta fallback (also an Intel Mac's assimp).
# .ci/run checks this file with actionlint.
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
      # README.md, set-up on Windows, step 1: the MSVC toolchain, x86_64 (the one russimp-sys has a
      # prebuilt assimp for).
      - name: Rust (stable, MSVC)
        run: |
          rustup update stable --no-self-update
          rustup default stable-x86_64-pc-windows-msvc
          rustc -vV
          if (-not (rustc -vV | Select-String -Quiet '^host: x86_64-pc-windows-msvc$')) { Write-Error "not the x86_64 MSVC toolchain"; exit 1 }
      # Step 2: bindgen (russimp-sys's build script) finds libclang in C:\Program Files\LLVM, where
      # `winget install LLVM.LLVM` puts it and where the runner has it, without LIBCLANG_PATH.
      - name: LLVM where the README's winget puts it
        run: |
          if (-not (Test-Path 'C:\Program Files\LLVM\bin\libclang.dll')) { Write-Error "no C:\Program Files\LLVM\bin\libclang.dll: the build would not find libclang as a student's does"; exit 1 }
          if ($env:LIBCLANG_PATH) { Write-Output "::warning::LIBCLANG_PATH is set on this runner ($env:LIBCLANG_PATH): the build does not find libclang the README's way" }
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
    # A student's Apple Silicon Mac, native: the arm64 toolchain and Homebrew's assimp (russimp-sys
    # has no prebuilt assimp for aarch64-apple-darwin; its build script links from
    # /opt/homebrew/lib), as README.md's set-up on macOS says.
    name: macOS (Apple Silicon, native arm64, Homebrew's assimp)
    runs-on: macos-15
    timeout-minutes: 120
    defaults:
      run:
        working-directory: Ivana Horvat-Šimić/irglab-rs
    steps:
      - uses: actions/checkout@v5
        with:
          path: Ivana Horvat-Šimić/irglab-rs
      - name: Rust (stable, the native arm64 toolchain rustup installs)
        run: |
          rustup update stable --no-self-update
          rustup default stable
          rustc -vV | grep '^host: aarch64-apple-darwin$'
      - name: assimp from Homebrew (README, macOS, Apple Silicon)
        run: brew install assimp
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
          # Homebrew's libassimp has an absolute install name, so the binary loads it from
          # /opt/homebrew wherever the folder is, and dist carries no copy: such a folder runs on
          # Macs with `brew install assimp`.
          otool -L "$lab/primjer-assimp" | grep -q '/opt/homebrew/.*libassimp'
          if ls "$lab"/libassimp*.dylib >/dev/null 2>&1; then
            echo "dist carried a libassimp on Apple Silicon: README.md says it loads Homebrew's"
            exit 1
          fi
          cd "$RUNNER_TEMP"
          "$lab/primjer-assimp"
          "$lab/primjer-assimp" "$lab/resources/kocka.obj"

  macos-rosetta:
    # The README's fallback for an Apple Silicon Mac without Homebrew's assimp: the x86_64
    # toolchain under Rosetta 2, which links russimp-sys's prebuilt x86_64 assimp (also what an
    # Intel Mac gets). primjer-assimp is the lab that imports models and needs no OpenGL, so it
    # shows the download, the link and the library's loading, with and without dist.
    name: macOS (Apple Silicon, x86_64 toolchain under Rosetta 2, prebuilt assimp)
    runs-on: macos-15
    timeout-minutes: 60
    defaults:
      run:
        working-directory: Ivana Horvat-Šimić/irglab-rs
    steps:
      - uses: actions/checkout@v5
        with:
          path: Ivana Horvat-Šimić/irglab-rs
      - name: Rosetta 2 and the x86_64 toolchain (README, macOS, the fallback)
        run: |
          sudo softwareupdate --install-rosetta --agree-to-license
          rustup toolchain install stable-x86_64-apple-darwin --profile minimal --force-non-host --no-self-update
          rustup override set stable-x86_64-apple-darwin
          rustc -vV | grep '^host: x86_64-apple-darwin$'
      - name: primjer-assimp and its tests
        run: |
          cargo xtask doctor
          cargo test -p primjer-assimp --locked
          cargo run -q -p primjer-assimp --locked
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
