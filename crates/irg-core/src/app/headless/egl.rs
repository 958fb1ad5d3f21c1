//! The EGL path: a surfaceless OpenGL 3.3 core context on the first EGL device that gives one,
//! Mesa's llvmpipe on a machine without a GPU. Not on macOS, which has no EGL.

use glutin::api::egl::{device::Device, display::Display};
use glutin::config::{Api, ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{
    ContextApi, ContextAttributesBuilder, GlProfile, PossiblyCurrentContext, Version,
};
use glutin::display::GlDisplay;

use super::choice::{checked_gl, KeepAlive, Made};

/// Why one EGL device gave no context.
#[derive(Debug, thiserror::Error)]
enum DeviceError {
    #[error("no EGL device found")]
    NoDevice,
    #[error(transparent)]
    Egl(#[from] glutin::error::Error),
    #[error("no OpenGL config on this EGL device")]
    NoConfig,
    #[error("{0}")]
    TooOld(String),
}

/// A context current on this thread on the first device that gives OpenGL 3.3 core.
pub(super) fn context() -> Result<Made, String> {
    let devices: Vec<Device> = Device::query_devices()
        .map_err(|e| format!("no EGL device could be listed: {e}"))?
        .collect();
    let mut last_error = DeviceError::NoDevice;
    for device in &devices {
        match on_device(device) {
            Ok(keep) => match checked_gl(keep) {
                Ok(made) => return Ok(made),
                Err(reason) => {
                    log::debug!("EGL device {:?}: {reason}", device.name());
                    last_error = DeviceError::TooOld(reason);
                }
            },
            Err(e) => {
                log::debug!("EGL device {:?} unusable: {e}", device.name());
                last_error = e;
            }
        }
    }
    Err(last_error.to_string())
}

fn on_device(device: &Device) -> Result<KeepAlive, DeviceError> {
    // SAFETY: no native display is passed, which `with_device` allows.
    let display = unsafe { Display::with_device(device, None) }?;
    let template = ConfigTemplateBuilder::new()
        .with_api(Api::OPENGL)
        .with_surface_type(ConfigSurfaceTypes::empty())
        .build();
    // SAFETY: the template is valid for this display.
    let config = unsafe { display.find_configs(template) }?
        .next()
        .ok_or(DeviceError::NoConfig)?;
    let attributes = ContextAttributesBuilder::new()
        .with_profile(GlProfile::Core)
        .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
        .with_debug(true)
        .build(None);
    // SAFETY: the config belongs to the display.
    let context =
        unsafe { display.create_context(&config, &attributes) }?.make_current_surfaceless()?;
    Ok(KeepAlive::Glutin {
        _context: PossiblyCurrentContext::Egl(context),
        _window: None,
        display: glutin::display::Display::Egl(display),
    })
}
