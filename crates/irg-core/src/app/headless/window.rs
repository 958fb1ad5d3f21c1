//! The invisible-window path (`window`): the context of a window that is never shown (WGL on
//! Windows, GLX or EGL on Linux), for machines whose EGL gives no surfaceless context. The window
//! itself is made by the windowed runner's `window::hidden`, which shares its config choice; here
//! its context is handed to the headless runner with the window kept alive behind it.

use super::choice::{checked_gl, KeepAlive, Made};
use crate::app::window::hidden;

/// A context current on this thread on a new invisible window.
pub(super) fn context() -> Result<Made, String> {
    let (window, context, display) = hidden::open()?;
    checked_gl(KeepAlive::Glutin {
        _context: context,
        _window: Some(window),
        display,
    })
}
