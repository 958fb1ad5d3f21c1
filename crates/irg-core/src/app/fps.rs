//! The frame-rate counter behind the FPS in the window title.
use std::time::{Duration, Instant};

/// Measures frames per second and frame time, reporting once per second (for the window title).
#[derive(Debug)]
pub struct FpsCounter {
    window_start: Instant,
    frames: u32,
    busy: Duration,
}

impl Default for FpsCounter {
    fn default() -> Self {
        Self::new()
    }
}

impl FpsCounter {
    /// Starts counting now.
    pub fn new() -> Self {
        FpsCounter {
            window_start: Instant::now(),
            frames: 0,
            busy: Duration::ZERO,
        }
    }

    /// Records one frame that took `work` to draw. Once a second has passed, returns the frames per
    /// second and the mean frame time in milliseconds over that second.
    pub fn frame(&mut self, now: Instant, work: Duration) -> Option<(f64, f64)> {
        self.frames += 1;
        self.busy += work;
        let elapsed = now.duration_since(self.window_start);
        if elapsed < Duration::from_secs(1) {
            return None;
        }
        let fps = self.frames as f64 / elapsed.as_secs_f64();
        let ms = self.busy.as_secs_f64() * 1000.0 / self.frames as f64;
        *self = FpsCounter {
            window_start: now,
            frames: 0,
            busy: Duration::ZERO,
        };
        Some((fps, ms))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_once_per_second() {
        let start = Instant::now();
        let mut f = FpsCounter {
            window_start: start,
            frames: 0,
            busy: Duration::ZERO,
        };
        for i in 1..60 {
            assert!(f
                .frame(
                    start + Duration::from_millis(i * 16),
                    Duration::from_millis(2)
                )
                .is_none());
        }
        let (fps, ms) = f
            .frame(
                start + Duration::from_millis(1000),
                Duration::from_millis(2),
            )
            .unwrap();
        assert!((fps - 60.0).abs() < 1e-9, "{fps}");
        assert!((ms - 2.0).abs() < 1e-9, "{ms}");
        assert!(f
            .frame(start + Duration::from_millis(1016), Duration::ZERO)
            .is_none());
    }
}
