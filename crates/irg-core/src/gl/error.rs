//! Typed errors of the GL wrappers. glow reports a failed `create_*` as a bare `String`; these
//! name what was being made, so a message says what failed.

use std::fmt;

/// The kinds of GL object the labs create, for [`GlError::Create`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GlObject {
    /// `glGenBuffers`: vertex, index or uniform data.
    Buffer,
    /// `glGenVertexArrays`: the attribute layout of a mesh.
    VertexArray,
    /// `glGenTextures`.
    Texture,
    /// `glGenFramebuffers`.
    Framebuffer,
    /// `glGenRenderbuffers`: a framebuffer attachment that is never sampled.
    Renderbuffer,
    /// `glCreateProgram`.
    Program,
    /// `glCreateShader`: one stage's object before it is linked.
    Shader,
}

impl fmt::Display for GlObject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            GlObject::Buffer => "buffer",
            GlObject::VertexArray => "vertex array",
            GlObject::Texture => "texture",
            GlObject::Framebuffer => "framebuffer",
            GlObject::Renderbuffer => "renderbuffer",
            GlObject::Program => "shader program",
            GlObject::Shader => "shader object",
        })
    }
}

/// Why a GL object could not be made or used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GlError {
    /// The driver returned no object (typically a lost context or no memory left).
    #[error("OpenGL could not create a {object}{}", reason_suffix(.reason))]
    Create {
        /// What was being created.
        object: GlObject,
        /// What glow or the driver said, possibly empty.
        reason: String,
    },
    /// `glCheckFramebufferStatus` did not say `GL_FRAMEBUFFER_COMPLETE`.
    #[error(
        "the {framebuffer} framebuffer is incomplete ({}, 0x{status:04X}), so nothing can be drawn into it",
        framebuffer_status_name(*.status)
    )]
    IncompleteFramebuffer {
        /// Which framebuffer, e.g. "offscreen" or "shadow map".
        framebuffer: &'static str,
        /// The status GL returned.
        status: u32,
    },
}

impl GlError {
    /// Turns the `String` error of a glow `create_*` call into a [`GlError::Create`], for
    /// `map_err`: `gl.create_buffer().map_err(GlError::creating(GlObject::Buffer))?`.
    pub fn creating(object: GlObject) -> impl FnOnce(String) -> GlError {
        move |reason| GlError::Create { object, reason }
    }
}

fn reason_suffix(reason: &str) -> String {
    let reason = reason.trim();
    if reason.is_empty() {
        String::new()
    } else {
        format!(": {reason}")
    }
}

/// The name of a `glCheckFramebufferStatus` result, e.g. `GL_FRAMEBUFFER_UNSUPPORTED`; the spec's
/// names are what a student can look up.
pub fn framebuffer_status_name(status: u32) -> &'static str {
    match status {
        glow::FRAMEBUFFER_COMPLETE => "GL_FRAMEBUFFER_COMPLETE",
        glow::FRAMEBUFFER_UNDEFINED => "GL_FRAMEBUFFER_UNDEFINED",
        glow::FRAMEBUFFER_INCOMPLETE_ATTACHMENT => "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT",
        glow::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT => {
            "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT"
        }
        glow::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER => "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER",
        glow::FRAMEBUFFER_INCOMPLETE_READ_BUFFER => "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER",
        glow::FRAMEBUFFER_UNSUPPORTED => "GL_FRAMEBUFFER_UNSUPPORTED",
        glow::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE => "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE",
        glow::FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS => "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS",
        // glCheckFramebufferStatus itself failed (a bad target): GL then returns 0.
        0 => "no status, the check itself failed",
        _ => "an unknown status",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn create_errors_name_the_object_and_the_reason() {
        let e = GlError::creating(GlObject::VertexArray)("out of memory".into());
        assert_eq!(
            e.to_string(),
            "OpenGL could not create a vertex array: out of memory"
        );
        let e = GlError::creating(GlObject::Program)(String::new());
        assert_eq!(e.to_string(), "OpenGL could not create a shader program");
    }

    #[test]
    fn incomplete_framebuffers_name_the_status() {
        let e = GlError::IncompleteFramebuffer {
            framebuffer: "offscreen",
            status: glow::FRAMEBUFFER_UNSUPPORTED,
        };
        assert_eq!(
            e.to_string(),
            "the offscreen framebuffer is incomplete (GL_FRAMEBUFFER_UNSUPPORTED, 0x8CDD), so nothing can be drawn into it"
        );
        assert_eq!(framebuffer_status_name(0x1234), "an unknown status");
    }
}
