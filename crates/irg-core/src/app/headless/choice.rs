//! Which headless path gives the context: [`HEADLESS_ENV`] or the platform's defaults, tried in
//! order, with an error that names each path tried and why it failed; and what keeps the context
//! that won alive. A path missing on this platform answers here with the reason, so the paths'
//! own files are compiled only where their API exists.

use std::ffi::{c_void, CStr, OsStr};

use glutin::context::PossiblyCurrentContext;
use glutin::display::{Display, GlDisplay};

use crate::app::window::hidden::HiddenWindow;
use crate::app::StartError;
use crate::gl::GlInfo;

/// The environment variable that forces a headless path: `egl`, `cgl` or `window`; unset (or
/// empty) tries [`HeadlessPath::DEFAULT`].
pub const HEADLESS_ENV: &str = "IRG_HEADLESS";

/// Where a headless context comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeadlessPath {
    /// A surfaceless context on an EGL device (Linux, and Windows where a driver has EGL).
    Egl,
    /// A CGL context without a drawable (macOS).
    Cgl,
    /// A context current on an invisible window.
    Window,
}

impl HeadlessPath {
    /// The paths tried when [`HEADLESS_ENV`] is unset, in order. macOS has no EGL, and there the
    /// invisible window cannot serve tests (winit's event loop is the main thread's alone), so
    /// CGL is its only path.
    pub const DEFAULT: &'static [HeadlessPath] = if cfg!(target_os = "macos") {
        &[HeadlessPath::Cgl]
    } else {
        &[HeadlessPath::Egl, HeadlessPath::Window]
    };

    /// The paths a value of [`HEADLESS_ENV`] asks for, in the order they are tried.
    pub fn requested(value: Option<&OsStr>) -> Result<&'static [HeadlessPath], StartError> {
        match value.map(OsStr::to_str) {
            None | Some(Some("")) => Ok(Self::DEFAULT),
            Some(Some("egl")) => Ok(&[HeadlessPath::Egl]),
            Some(Some("cgl")) => Ok(&[HeadlessPath::Cgl]),
            Some(Some("window")) => Ok(&[HeadlessPath::Window]),
            Some(_) => Err(StartError::Environment {
                name: HEADLESS_ENV,
                value: value
                    .map(|v| v.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                expected: "`egl`, `cgl` (macOS), `window`, or unset (CGL on macOS; elsewhere \
                           the EGL device, then an invisible window)",
            }),
        }
    }

    /// The value of [`HEADLESS_ENV`] that forces this path.
    pub fn name(self) -> &'static str {
        match self {
            HeadlessPath::Egl => "egl",
            HeadlessPath::Cgl => "cgl",
            HeadlessPath::Window => "window",
        }
    }

    /// How the log and error messages name the path.
    pub fn describe(self) -> &'static str {
        match self {
            HeadlessPath::Egl => "EGL device",
            HeadlessPath::Cgl => "CGL context",
            HeadlessPath::Window => "invisible window",
        }
    }
}

/// Why no path gave a context: each tried path with its reason, and what to install or run for
/// those paths.
fn no_context(forced: bool, failures: &[(HeadlessPath, String)]) -> StartError {
    let tried: Vec<HeadlessPath> = failures.iter().map(|(p, _)| *p).collect();
    let how = match tried[..] {
        [HeadlessPath::Egl] => {
            "the EGL path needs libEGL and Mesa: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri"
        }
        [HeadlessPath::Cgl] if cfg!(target_os = "macos") => {
            "CGL comes with macOS (OpenGL 4.1 core); a virtual machine may have no OpenGL renderer"
        }
        [HeadlessPath::Cgl] => "CGL is macOS' only: unset IRG_HEADLESS, or set it to egl or window",
        [HeadlessPath::Window] => {
            "the window path needs a display: run it in a desktop session or under `xvfb-run -a`"
        }
        _ => {
            "headless runs need libEGL and Mesa (apt-get install libegl1 libegl-mesa0 \
             libgl1-mesa-dri) or a display for an invisible window (a desktop session, or \
             `xvfb-run -a`)"
        }
    };
    let what = if forced {
        format!(
            "cannot create a headless OpenGL 3.3 core context ({HEADLESS_ENV}={})",
            tried[0].name()
        )
    } else {
        "cannot create a headless OpenGL 3.3 core context".to_string()
    };
    StartError::NoOpenGl {
        what,
        detail: failures
            .iter()
            .map(|(path, reason)| format!("{}: {reason}", path.describe()))
            .collect::<Vec<_>>()
            .join("; "),
        how,
    }
}

/// An OpenGL 3.3 core context current on this thread that shows nothing.
pub(super) struct HeadlessGl {
    /// The glow context.
    pub(super) gl: glow::Context,
    /// What keeps `gl`'s context alive; the run holds it after everything that draws.
    pub(super) keep: KeepAlive,
}

/// What the glow context needs alive.
// One per headless run, so the size of the glutin variant beside CGL's pointer costs nothing.
#[allow(clippy::large_enum_variant)]
pub(super) enum KeepAlive {
    /// A glutin context. Field order is drop order: the context goes before the hidden window's
    /// surface and window, the display last.
    Glutin {
        _context: PossiblyCurrentContext,
        _window: Option<HiddenWindow>,
        display: Display,
    },
    /// A CGL context of its own.
    #[cfg(target_os = "macos")]
    Cgl(super::cgl::Context),
}

impl KeepAlive {
    /// The address of the GL function `name` in the context's own API, null when it lacks it.
    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        match self {
            KeepAlive::Glutin { display, .. } => display.get_proc_address(name),
            #[cfg(target_os = "macos")]
            KeepAlive::Cgl(context) => context.get_proc_address(name),
        }
    }

    /// The API and its version, for the log.
    fn version_string(&self) -> String {
        match self {
            KeepAlive::Glutin { display, .. } => display.version_string(),
            #[cfg(target_os = "macos")]
            KeepAlive::Cgl(_) => "Apple CGL".to_string(),
        }
    }
}

/// A made context that is current on this thread, with GL loaded and what it offers.
pub(super) type Made = (KeepAlive, glow::Context, GlInfo);

/// Loads GL for the context current on this thread and checks that it is OpenGL 3.3 core; `Err`
/// says what it is instead.
pub(super) fn checked_gl(keep: KeepAlive) -> Result<Made, String> {
    // SAFETY: the context is current on this thread; symbols come from its own API.
    let gl = unsafe { glow::Context::from_loader_function_cstr(|s| keep.get_proc_address(s)) };
    let info = GlInfo::query(&gl);
    if !info.meets_requirement() {
        return Err(format!(
            "it offers OpenGL {} ({}), 3.3 is needed",
            info.version, info.renderer
        ));
    }
    Ok((keep, gl, info))
}

impl HeadlessGl {
    /// Creates the context by the paths [`HEADLESS_ENV`] asks for, the first that works.
    pub(super) fn new() -> Result<Self, StartError> {
        let value = std::env::var_os(HEADLESS_ENV);
        let paths = HeadlessPath::requested(value.as_deref())?;
        let mut failures = Vec::new();
        for &path in paths {
            let made = match path {
                HeadlessPath::Egl => egl_context(),
                HeadlessPath::Cgl => cgl_context(),
                HeadlessPath::Window => super::window::context(),
            };
            match made {
                Ok((keep, gl, info)) => {
                    log::info!(
                        "OpenGL {} on {} (headless: {}, {})",
                        info.version,
                        info.renderer,
                        path.describe(),
                        keep.version_string()
                    );
                    return Ok(HeadlessGl { gl, keep });
                }
                Err(reason) => {
                    log::debug!("headless path {}: {reason}", path.describe());
                    failures.push((path, reason));
                }
            }
        }
        Err(no_context(paths.len() == 1, &failures))
    }
}

/// The EGL path: the first EGL device that gives a surfaceless context (`egl`).
#[cfg(not(target_vendor = "apple"))]
fn egl_context() -> Result<Made, String> {
    super::egl::context()
}

/// The EGL path on macOS, which has no EGL.
#[cfg(target_vendor = "apple")]
fn egl_context() -> Result<Made, String> {
    Err("macOS has no EGL: its windowless path is CGL (IRG_HEADLESS=cgl)".into())
}

/// The CGL path: macOS' own windowless context (`cgl`).
#[cfg(target_os = "macos")]
fn cgl_context() -> Result<Made, String> {
    checked_gl(KeepAlive::Cgl(super::cgl::Context::new()?))
}

/// The CGL path elsewhere: CGL is macOS'.
#[cfg(not(target_os = "macos"))]
fn cgl_context() -> Result<Made, String> {
    Err("CGL is macOS' OpenGL API; here the windowless path is the EGL device".into())
}

#[cfg(test)]
mod tests {
    use super::*;
    use HeadlessPath::{Cgl, Egl, Window};

    #[test]
    fn irg_headless_picks_the_paths_and_a_typo_is_an_error() {
        let paths = |v: Option<&str>| HeadlessPath::requested(v.map(OsStr::new));
        let default: &[HeadlessPath] = if cfg!(target_os = "macos") {
            &[Cgl]
        } else {
            &[Egl, Window]
        };
        assert_eq!(paths(None).ok(), Some(default));
        assert_eq!(paths(Some("")).ok(), Some(default));
        assert_eq!(paths(Some("egl")).ok(), Some(&[Egl][..]));
        assert_eq!(paths(Some("cgl")).ok(), Some(&[Cgl][..]));
        assert_eq!(paths(Some("window")).ok(), Some(&[Window][..]));
        for path in [Egl, Cgl, Window] {
            assert_eq!(paths(Some(path.name())).ok(), Some(&[path][..]));
        }
        for typo in ["EGL", "windows", "glx"] {
            let err = paths(Some(typo)).map(|_| ()).unwrap_err().to_string();
            assert!(
                err.contains(&format!("IRG_HEADLESS=\"{typo}\""))
                    && err.contains("`egl`, `cgl` (macOS), `window`"),
                "{err}"
            );
        }
    }

    /// Off macOS, asking for CGL fails with a reason instead of trying anything.
    #[cfg(not(target_os = "macos"))]
    #[test]
    fn cgl_off_macos_is_a_clear_error() {
        let err = cgl_context().map(|_| ()).unwrap_err();
        assert!(err.contains("CGL is macOS'"), "{err}");
        let forced = no_context(true, &[(Cgl, err)]).to_string();
        assert!(
            forced.contains("(IRG_HEADLESS=cgl): CGL context: CGL is macOS'")
                && forced.contains("unset IRG_HEADLESS, or set it to egl or window"),
            "{forced}"
        );
    }

    #[test]
    fn without_a_context_the_error_names_each_path_tried_and_the_doctor() {
        let both = no_context(
            false,
            &[
                (Egl, "no EGL device found".into()),
                (Window, "cannot start winit's event loop: no display".into()),
            ],
        )
        .to_string();
        assert!(
            both.starts_with(
                "cannot create a headless OpenGL 3.3 core context: EGL device: no EGL device \
                 found; invisible window: cannot start winit's event loop: no display\n"
            ),
            "{both}"
        );
        for needed in ["libegl1", "xvfb-run -a", "cargo xtask doctor"] {
            assert!(both.contains(needed), "{needed} missing: {both}");
        }
        let window = no_context(true, &[(Window, "no display".into())]).to_string();
        assert!(
            window.contains("(IRG_HEADLESS=window): invisible window: no display"),
            "{window}"
        );
        assert!(
            window.contains("xvfb-run -a") && !window.contains("libegl1"),
            "{window}"
        );
        let egl = no_context(true, &[(Egl, "no EGL device found".into())]).to_string();
        assert!(egl.contains("(IRG_HEADLESS=egl): EGL device:"), "{egl}");
        assert!(egl.contains("libegl1") && !egl.contains("xvfb"), "{egl}");
    }
}
