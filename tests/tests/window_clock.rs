//! `Ctx::time` in a window is the wall-clock time since the program started (lab 3's `u_time`,
//! manual line 526), not a sum of frame times: it starts with the start-up already counted, and a
//! stall of a quarter of a second shows in full (the `dt` that `update` gets is clamped to 0.1 s,
//! the clock is not). Runs the `clock` exercise in a real window under Xvfb; `.ci/run` runs it
//! (`cargo test -p irg-tests --test window_clock -- --ignored`).

use std::process::Command;

/// (time, wall) of each update the clock printed.
fn clock_readings() -> Vec<(f64, f64)> {
    let output = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 640x480x24"])
        .arg(env!("CARGO_BIN_EXE_clock"))
        .args(["--frames", "6"])
        .output()
        .unwrap_or_else(|e| panic!("cannot run xvfb-run ({e}): apt-get install xvfb xauth"));
    assert!(
        output.status.success(),
        "the clock exercise failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            match w.as_slice() {
                ["update", _, "time", t, "wall", wall] => {
                    Some((t.parse().ok()?, wall.parse().ok()?))
                }
                _ => None,
            }
        })
        .collect()
}

#[test]
#[ignore = "needs Xvfb; .ci/run runs it"]
fn the_window_clock_is_the_wall_clock_since_the_start() {
    let readings = clock_readings();
    assert!(readings.len() >= 5, "{readings:?}");
    for (i, (time, wall)) in readings.iter().enumerate() {
        // The runtime's clock starts as `irg_core::run` is entered, right after main did.
        assert!(
            (wall - time).abs() < 0.01,
            "update {}: the clock says {time} s, {wall} s have passed since the start",
            i + 1
        );
    }
    // The third update stalled for 0.25 s; the fourth sees all of it.
    let (third, fourth) = (readings[2].0, readings[3].0);
    assert!(
        fourth - third >= 0.25,
        "a stall of 0.25 s moved the clock by {} s",
        fourth - third
    );
}
