//! GL errors made visible: `KHR_debug` messages to `log`, and a counter that tests assert on.
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

use glow::HasContext;

/// Counts the GL errors a run produced, from `KHR_debug` messages and from `glGetError` polls, so a
/// headless test can assert that a whole run was clean.
#[derive(Debug, Clone, Default)]
pub struct GlErrorCounter(Arc<AtomicU32>);

impl GlErrorCounter {
    /// Number of errors seen so far.
    pub fn count(&self) -> u32 {
        self.0.load(Ordering::Relaxed)
    }

    fn add(&self, n: u32) {
        self.0.fetch_add(n, Ordering::Relaxed);
    }

    /// Routes `KHR_debug` output to `log` (errors as errors) where the driver offers it. Must be
    /// called before the context is shared, because glow needs `&mut` to install the callback.
    pub fn install(&self, gl: &mut glow::Context) {
        let has_debug = gl.supported_extensions().contains("GL_KHR_debug") || {
            let v = gl.version();
            (v.major, v.minor) >= (4, 3)
        };
        if !has_debug {
            log::debug!("GL_KHR_debug not available: GL errors are only counted by glGetError");
            return;
        }
        let counter = self.clone();
        // SAFETY: the callback only touches an atomic and the logger, both thread-safe.
        unsafe {
            gl.enable(glow::DEBUG_OUTPUT);
            // Synchronous output puts the message on the stack of the call that caused it.
            gl.enable(glow::DEBUG_OUTPUT_SYNCHRONOUS);
            gl.debug_message_callback(move |source, kind, id, severity, message| {
                if source == glow::DEBUG_SOURCE_SHADER_COMPILER {
                    // Compile and link failures come back as ShaderError values with file:line;
                    // only errors of the API itself count as GL errors.
                    log::debug!("GL shader compiler: {message}");
                } else if kind == glow::DEBUG_TYPE_ERROR {
                    counter.add(1);
                    log::error!("GL error {id}: {message}");
                } else if severity == glow::DEBUG_SEVERITY_HIGH
                    || severity == glow::DEBUG_SEVERITY_MEDIUM
                {
                    log::warn!("GL: {message}");
                } else {
                    log::trace!("GL: {message}");
                }
            });
        }
    }

    /// Drains `glGetError` and counts what it held; returns the number found now.
    pub fn poll(&self, gl: &glow::Context) -> u32 {
        let mut found = 0;
        // SAFETY: glGetError has no preconditions. The loop is bounded: GL keeps one flag per error kind.
        unsafe {
            for _ in 0..16 {
                let e = gl.get_error();
                if e == glow::NO_ERROR {
                    break;
                }
                log::error!("glGetError: 0x{e:04X}");
                found += 1;
            }
        }
        self.add(found);
        found
    }
}
