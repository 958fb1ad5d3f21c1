//! The CGL path (macOS): an OpenGL core context with no window and no drawable, current on the
//! calling thread, the counterpart of a surfaceless context on an EGL device.
//!
//! It talks to CGL directly rather than through glutin: glutin's CGL contexts are
//! `NSOpenGLContext`s, and making one current sends work to the main thread's dispatch queue,
//! which a test thread would wait on forever (libtest's main thread never runs it). winit, for
//! the invisible window, may only run on the main thread at all. Plain CGL has neither limit, so
//! every test thread gets its own context, as on Linux.

use std::ffi::{c_void, CStr};
use std::ptr;

use cgl::{
    kCGLNoError, kCGLPFAAllowOfflineRenderers, kCGLPFAAlphaSize, kCGLPFAColorSize,
    kCGLPFADepthSize, kCGLPFAOpenGLProfile, kCGLPFAStencilSize, CGLChoosePixelFormat,
    CGLContextObj, CGLCreateContext, CGLDestroyContext, CGLDestroyPixelFormat, CGLError,
    CGLErrorString, CGLGetCurrentContext, CGLPixelFormatAttribute, CGLPixelFormatObj,
    CGLSetCurrentContext, GLint,
};

/// `kCGLOGLPVersion_3_2_Core` of OpenGL.h (the cgl crate lacks it): the newest core profile the
/// renderer has, 4.1 on every Mac that runs a current macOS, so 3.3 core shaders compile.
const CORE_PROFILE: CGLPixelFormatAttribute = 0x3200;

/// A CGL context current on the thread that made it; dropping it releases and destroys it.
pub(super) struct Context {
    raw: CGLContextObj,
}

impl Context {
    /// Makes a core-profile context and makes it current on this thread. `Err` is the reason.
    pub(super) fn new() -> Result<Self, String> {
        // Frames go into the runtime's offscreen framebuffer; these sizes only pick a renderer
        // that can draw the same formats.
        let attributes: [CGLPixelFormatAttribute; 12] = [
            kCGLPFAOpenGLProfile,
            CORE_PROFILE,
            kCGLPFAColorSize,
            24,
            kCGLPFAAlphaSize,
            8,
            kCGLPFADepthSize,
            24,
            kCGLPFAStencilSize,
            8,
            // A renderer without a display (the second GPU of a laptop, a Mac mini without a
            // screen, a virtual machine's software renderer) is fine: nothing is shown.
            kCGLPFAAllowOfflineRenderers,
            // The end of the list.
            0,
        ];
        let mut format: CGLPixelFormatObj = ptr::null_mut();
        let mut formats: GLint = 0;
        // SAFETY: the list ends with 0, as CGL requires; both out-pointers are valid.
        check("CGLChoosePixelFormat", unsafe {
            CGLChoosePixelFormat(attributes.as_ptr(), &mut format, &mut formats)
        })?;
        if format.is_null() {
            return Err("no CGL renderer offers an OpenGL core profile of 3.2 or later".into());
        }
        let mut raw: CGLContextObj = ptr::null_mut();
        // SAFETY: `format` is a live pixel format; no context is shared.
        let created = unsafe { CGLCreateContext(format, ptr::null_mut(), &mut raw) };
        // SAFETY: a context holds its own reference to its pixel format.
        unsafe { CGLDestroyPixelFormat(format) };
        check("CGLCreateContext", created)?;
        let context = Context { raw };
        // SAFETY: `raw` is the live context just made.
        check("CGLSetCurrentContext", unsafe {
            CGLSetCurrentContext(context.raw)
        })?;
        Ok(context)
    }

    /// The address of the GL function `name`, null when the renderer lacks it.
    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        // SAFETY: `name` is a C string; RTLD_DEFAULT searches every loaded image, among them
        // OpenGL.framework, which the cgl crate links.
        unsafe { libc::dlsym(libc::RTLD_DEFAULT, name.as_ptr()) }.cast_const()
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        // SAFETY: `raw` is live until here; it is released first if this thread still uses it.
        unsafe {
            if CGLGetCurrentContext() == self.raw {
                CGLSetCurrentContext(ptr::null_mut());
            }
            CGLDestroyContext(self.raw);
        }
    }
}

/// `Ok` for `kCGLNoError`, else the call's name with CGL's own words for the error.
fn check(call: &str, error: CGLError) -> Result<(), String> {
    if error == kCGLNoError {
        return Ok(());
    }
    // SAFETY: CGLErrorString returns a static C string for every code, known or not.
    let text = unsafe { CStr::from_ptr(CGLErrorString(error)) };
    Err(format!(
        "{call} failed: {} ({error})",
        text.to_string_lossy()
    ))
}
