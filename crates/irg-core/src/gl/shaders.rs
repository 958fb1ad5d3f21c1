//! The shader programs a run has loaded, kept for hot reload: an edited file rebuilds every
//! program that uses it, and a broken edit keeps the program that worked.

use std::path::PathBuf;
use std::rc::Rc;

use super::{Shader, ShaderError, ShaderSource, WeakShader};
use crate::assets::Assets;

/// Loads programs from `shaders/` and remembers them (weakly: a program the exercise drops is
/// forgotten), so that [`reload`](Self::reload) can rebuild the ones an edit touched. The runtime
/// context holds one; exercises reach it through `Ctx::load_shader`.
pub struct ShaderLibrary {
    gl: Rc<glow::Context>,
    assets: Assets,
    loaded: Vec<WeakShader>,
}

impl ShaderLibrary {
    /// A library for programs on `gl` from the shader folders of `assets`.
    pub fn new(gl: Rc<glow::Context>, assets: Assets) -> Self {
        ShaderLibrary {
            gl,
            assets,
            loaded: Vec::new(),
        }
    }

    /// The GL context the programs live on.
    pub fn gl(&self) -> &Rc<glow::Context> {
        &self.gl
    }

    /// Where shader files are found.
    pub fn assets(&self) -> &Assets {
        &self.assets
    }

    /// Compiles and links a program from files under `shaders/` and registers it for reload.
    pub fn load<'a, S>(&mut self, files: &[S]) -> Result<Shader, ShaderError>
    where
        S: Into<ShaderSource<'a>> + Copy,
    {
        let shader = Shader::from_files(&self.gl, &self.assets, files)?;
        self.loaded.push(shader.downgrade());
        Ok(shader)
    }

    /// Rebuilds every live program that uses one of `changed`. A failure is printed with
    /// file:line and leaves the old program in use. A rebuilt program is a new GL program, so its
    /// uniforms start at their defaults again: exercises set theirs every frame. Returns how many
    /// programs were rebuilt.
    pub fn reload(&mut self, changed: &[PathBuf]) -> usize {
        self.loaded.retain(|w| w.upgrade().is_some());
        let mut rebuilt = 0;
        for shader in self.loaded.iter().filter_map(WeakShader::upgrade) {
            if !changed.iter().any(|c| shader.uses_file(c)) {
                continue;
            }
            match shader.reload() {
                Ok(()) => {
                    rebuilt += 1;
                    eprintln!("reloaded {shader:?}");
                }
                Err(e) => eprintln!("shader reload failed, keeping the previous program:\n{e}"),
            }
        }
        rebuilt
    }
}
