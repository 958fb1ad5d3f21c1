//! Shader programs from files: compile errors as `file:line:column`, cached uniforms, reload.
use std::cell::{Cell, RefCell};
use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::rc::{Rc, Weak};

use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use glow::HasContext;

use super::{GlError, GlObject};
use crate::assets::{same_file, AssetError, Assets};

/// A programmable stage. A shader file's extension names it (`.vert`, `.geom`, `.frag`); a file
/// with a neutral extension is given one with [`ShaderStage::file`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ShaderStage {
    /// `.vert`
    Vertex,
    /// `.geom`
    Geometry,
    /// `.frag`
    Fragment,
}

impl ShaderStage {
    /// The stage a file's extension names, if any.
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()? {
            "vert" | "vs" => Some(Self::Vertex),
            "geom" | "gs" => Some(Self::Geometry),
            "frag" | "fs" => Some(Self::Fragment),
            _ => None,
        }
    }

    /// A file under `shaders/` compiled as this stage, whatever its extension says. GLSL 3.30 has
    /// no `#include`, so a function several programs share is a file of its own, linked into the
    /// stage that calls it: `ShaderStage::Geometry.file("vjezba8c/lighting.glsl")`.
    pub const fn file(self, path: &str) -> ShaderSource<'_> {
        ShaderSource {
            path,
            stage: Some(self),
        }
    }

    fn gl_enum(self) -> u32 {
        match self {
            Self::Vertex => glow::VERTEX_SHADER,
            Self::Geometry => glow::GEOMETRY_SHADER,
            Self::Fragment => glow::FRAGMENT_SHADER,
        }
    }
}

/// One file of a program: its path under `shaders/` and the stage it is compiled as.
///
/// A plain path converts into a source whose stage follows the extension, so
/// `&["vjezba4/wire.vert", "vjezba4/wire.frag"]` is a list of sources as it stands. A file with a
/// neutral extension, such as a function that several stages share, names its stage with
/// [`ShaderStage::file`]:
///
/// ```
/// use irg_core::gl::{ShaderSource, ShaderStage};
///
/// let phong = [
///     ShaderSource::file("vjezba8c/phong.vert"),
///     ShaderSource::file("vjezba8c/phong.frag"),
///     ShaderStage::Fragment.file("vjezba8c/lighting.glsl"),
/// ];
/// assert_eq!(phong[0].stage(), Some(ShaderStage::Vertex));
/// assert_eq!(phong[2].stage(), Some(ShaderStage::Fragment));
/// assert_eq!(ShaderSource::from("vjezba8c/lighting.glsl").stage(), None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShaderSource<'a> {
    path: &'a str,
    /// `None`: the extension decides, when the program is built.
    stage: Option<ShaderStage>,
}

impl<'a> ShaderSource<'a> {
    /// A file whose extension (`.vert`, `.geom`, `.frag`) names its stage.
    pub const fn file(path: &'a str) -> Self {
        ShaderSource { path, stage: None }
    }

    /// The path under `shaders/`, as given.
    pub const fn path(&self) -> &'a str {
        self.path
    }

    /// The stage the file is compiled as: the one named, else the extension's; `None` when neither
    /// says (building the program then fails with [`ShaderError::UnknownStage`]).
    pub fn stage(&self) -> Option<ShaderStage> {
        self.stage
            .or_else(|| ShaderStage::from_path(Path::new(self.path)))
    }
}

impl<'a> From<&'a str> for ShaderSource<'a> {
    /// The stage follows the extension, as [`ShaderSource::file`].
    fn from(path: &'a str) -> Self {
        ShaderSource::file(path)
    }
}

/// One message of a driver's compile log, mapped back to the source file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// 1-based line in the shader file, when the driver said which.
    pub line: Option<u32>,
    /// Column, when the driver said (Mesa does).
    pub column: Option<u32>,
    /// The driver's words.
    pub message: String,
}

/// Why a shader program could not be built.
#[derive(Debug, thiserror::Error)]
pub enum ShaderError {
    /// The file is in none of the asset folders.
    #[error(transparent)]
    Missing(#[from] AssetError),
    /// The file exists but could not be read.
    #[error("{}: cannot read shader: {source}", file.display())]
    Read {
        /// The file.
        file: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// Neither the program nor the extension says which stage the file is.
    #[error("{}: the extension names no shader stage; use .vert, .geom or .frag, or name the stage as in ShaderStage::Fragment.file(\"...\")", file.display())]
    UnknownStage {
        /// The file.
        file: PathBuf,
    },
    /// The driver rejected a stage; every message names `file:line`.
    #[error("{}", format_compile(file, diagnostics, log))]
    Compile {
        /// The file (or label) of the stage.
        file: String,
        /// Messages parsed from the log, with lines.
        diagnostics: Vec<Diagnostic>,
        /// The log as the driver wrote it.
        log: String,
    },
    /// The stages compiled but do not link.
    #[error("linking {files} failed:\n{log}")]
    Link {
        /// The files of the program, comma separated.
        files: String,
        /// The driver's log.
        log: String,
    },
    /// GL refused to create the program or a shader object.
    #[error(transparent)]
    Gl(#[from] GlError),
}

fn format_compile(file: &str, diagnostics: &[Diagnostic], log: &str) -> String {
    if diagnostics.is_empty() {
        return format!("{file}: compile error:\n{}", log.trim_end());
    }
    let mut out = String::new();
    for d in diagnostics {
        let place = match (d.line, d.column) {
            (Some(l), Some(c)) => format!("{file}:{l}:{c}"),
            (Some(l), None) => format!("{file}:{l}"),
            _ => file.to_string(),
        };
        out.push_str(&format!("{place}: {}\n", d.message));
    }
    out.truncate(out.trim_end().len());
    out
}

/// Parses a driver's compile log into messages with line numbers. Drivers disagree on the format:
/// Mesa writes `0:12(5): error: ...`, NVIDIA `0(12) : error C0000: ...`, AMD and Intel on Windows
/// `ERROR: 0:12: ...`. A line that matches none is kept as a message without a position.
pub fn parse_log(log: &str) -> Vec<Diagnostic> {
    log.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .map(parse_log_line)
        .collect()
}

fn parse_log_line(line: &str) -> Diagnostic {
    let unplaced = || Diagnostic {
        line: None,
        column: None,
        message: line.to_string(),
    };
    let body = line
        .strip_prefix("ERROR: ")
        .or_else(|| line.strip_prefix("WARNING: "))
        .unwrap_or(line);
    let Some(rest) = body.strip_prefix(|c: char| c.is_ascii_digit()) else {
        return unplaced();
    };
    let rest = rest.trim_start_matches(|c: char| c.is_ascii_digit());
    let number = |s: &str| -> Option<(u32, usize)> {
        let end = s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len());
        s[..end].parse().ok().map(|n| (n, end))
    };
    let (line_no, column, message) = if let Some(r) = rest.strip_prefix(':') {
        // Mesa "0:12(5): msg" or AMD "0:12: msg"
        let Some((l, end)) = number(r) else {
            return unplaced();
        };
        let r = &r[end..];
        if let Some(r2) = r.strip_prefix('(') {
            let Some((c, end)) = number(r2) else {
                return unplaced();
            };
            (l, Some(c), r2[end..].trim_start_matches(')'))
        } else {
            (l, None, r)
        }
    } else if let Some(r) = rest.strip_prefix('(') {
        // NVIDIA "0(12) : msg"
        let Some((l, end)) = number(r) else {
            return unplaced();
        };
        (l, None, r[end..].trim_start_matches(')'))
    } else {
        return unplaced();
    };
    let message = message
        .trim_start()
        .trim_start_matches(':')
        .trim()
        .to_string();
    Diagnostic {
        line: Some(line_no),
        column,
        message,
    }
}

/// Where a stage's source comes from.
#[derive(Debug, Clone)]
enum Source {
    /// A file found through the asset resolver: reloadable.
    File(PathBuf),
    /// Source text given directly (tests, generated code), with a label for messages.
    Text { label: String, text: String },
}

impl Source {
    fn label(&self) -> String {
        match self {
            Source::File(p) => p.display().to_string(),
            Source::Text { label, .. } => label.clone(),
        }
    }

    fn text(&self) -> Result<String, ShaderError> {
        let text = match self {
            Source::File(p) => std::fs::read_to_string(p).map_err(|source| ShaderError::Read {
                file: p.clone(),
                source,
            })?,
            Source::Text { text, .. } => text.clone(),
        };
        // The student starter's GLSL regions carry this line; a shader cannot print, so its loader
        // says what is still to be written (see `crate::missing`).
        for todo in text
            .lines()
            .filter_map(|l| l.trim().strip_prefix("// TODO(student):"))
        {
            crate::missing::report(&format!("{}: {}", self.label(), todo.trim()));
        }
        Ok(text)
    }
}

struct ShaderInner {
    gl: Rc<glow::Context>,
    stages: Vec<(ShaderStage, Source)>,
    program: Cell<glow::Program>,
    uniforms: RefCell<HashMap<String, Option<glow::UniformLocation>>>,
}

impl Drop for ShaderInner {
    fn drop(&mut self) {
        // SAFETY: the program belongs to this context and nothing uses it after the last handle.
        unsafe { self.gl.delete_program(self.program.get()) };
    }
}

/// A linked GLSL program of a vertex and a fragment stage, optionally with a geometry stage.
///
/// Cloning gives another handle to the same program. Uniform locations are looked up once and
/// cached. A program loaded from files can be rebuilt with [`Shader::reload`]; if the new source does
/// not compile, the last good program stays in use, which is what keeps a window alive while a
/// student edits a shader. A reload that succeeds starts with every uniform at its default, so
/// uniforms are set every frame.
#[derive(Clone)]
pub struct Shader {
    inner: Rc<ShaderInner>,
}

impl fmt::Debug for Shader {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let labels: Vec<String> = self.inner.stages.iter().map(|(_, s)| s.label()).collect();
        f.debug_struct("Shader").field("stages", &labels).finish()
    }
}

/// A handle to a [`Shader`] that does not keep it alive: the runtime's hot-reload list holds
/// these, so a program the exercise dropped is freed and never rebuilt.
#[derive(Clone)]
pub struct WeakShader(Weak<ShaderInner>);

impl WeakShader {
    /// The shader, if it is still in use.
    pub fn upgrade(&self) -> Option<Shader> {
        self.0.upgrade().map(|inner| Shader { inner })
    }
}

impl Shader {
    /// A handle that does not keep the program alive.
    pub fn downgrade(&self) -> WeakShader {
        WeakShader(Rc::downgrade(&self.inner))
    }

    /// Builds a program from shader files under `shaders/`. Each file is compiled as its own
    /// shader object, so several files may share a stage, and errors name the file they are in.
    ///
    /// Plain paths take the stage from the extension: `&["primjer-opengl/vertex_color.vert",
    /// "primjer-opengl/vertex_color.frag"]`. A list of [`ShaderSource`]s may also name a stage:
    /// `&[ShaderSource::file("vjezba8c/phong.vert"),
    /// ShaderSource::file("vjezba8c/phong.frag"), ShaderStage::Fragment.file("vjezba8c/lighting.glsl")]`.
    pub fn from_files<'a, S>(
        gl: &Rc<glow::Context>,
        assets: &Assets,
        files: &[S],
    ) -> Result<Self, ShaderError>
    where
        S: Into<ShaderSource<'a>> + Copy,
    {
        let mut stages = Vec::with_capacity(files.len());
        for &file in files {
            let source: ShaderSource<'a> = file.into();
            let path = assets.shader(source.path())?;
            let stage = source
                .stage()
                .ok_or_else(|| ShaderError::UnknownStage { file: path.clone() })?;
            stages.push((stage, Source::File(path)));
        }
        Self::build(gl, stages)
    }

    /// Builds a program from source text; `label` names each stage in error messages.
    pub fn from_sources(
        gl: &Rc<glow::Context>,
        stages: &[(ShaderStage, &str, &str)],
    ) -> Result<Self, ShaderError> {
        let stages = stages
            .iter()
            .map(|(stage, label, text)| {
                (
                    *stage,
                    Source::Text {
                        label: label.to_string(),
                        text: text.to_string(),
                    },
                )
            })
            .collect();
        Self::build(gl, stages)
    }

    fn build(
        gl: &Rc<glow::Context>,
        stages: Vec<(ShaderStage, Source)>,
    ) -> Result<Self, ShaderError> {
        let program = link(gl, &stages)?;
        Ok(Shader {
            inner: Rc::new(ShaderInner {
                gl: Rc::clone(gl),
                stages,
                program: Cell::new(program),
                uniforms: RefCell::new(HashMap::new()),
            }),
        })
    }

    /// Re-reads the files and rebuilds the program. On failure the previous program stays in use
    /// and the error says why.
    ///
    /// On success this is a new GL program: every uniform is back at its default (zero, or its
    /// initialiser in the GLSL), whatever was set on the old one, and locations are looked up
    /// afresh. An exercise therefore sets its uniforms every frame (in `render`), never only once
    /// after loading, or an edited shader draws with zeros (a black picture, every vertex at the
    /// origin).
    pub fn reload(&self) -> Result<(), ShaderError> {
        let new = link(&self.inner.gl, &self.inner.stages)?;
        let old = self.inner.program.replace(new);
        // SAFETY: `old` belonged to this shader; callers bind programs only through `bind`.
        unsafe { self.inner.gl.delete_program(old) };
        self.inner.uniforms.borrow_mut().clear();
        Ok(())
    }

    /// Whether the program was built from `path` (a changed file triggers a reload).
    pub fn uses_file(&self, path: &Path) -> bool {
        self.inner.stages.iter().any(|(_, s)| match s {
            Source::File(p) => same_file(p, path),
            Source::Text { .. } => false,
        })
    }

    /// The GL program, for calls this wrapper does not cover.
    pub fn program(&self) -> glow::Program {
        self.inner.program.get()
    }

    /// `glUseProgram`: uniforms set afterwards go to this program.
    pub fn bind(&self) {
        // SAFETY: the program is alive as long as `self`.
        unsafe { self.inner.gl.use_program(Some(self.program())) };
    }

    /// The location of a uniform, cached; `None` when the program has no active uniform of that
    /// name (GL optimises unused uniforms away, so that is not an error).
    pub fn location(&self, name: &str) -> Option<glow::UniformLocation> {
        if let Some(loc) = self.inner.uniforms.borrow().get(name) {
            return *loc;
        }
        // SAFETY: plain query on a linked program.
        let loc = unsafe { self.inner.gl.get_uniform_location(self.program(), name) };
        if loc.is_none() {
            log::debug!("uniform `{name}` is not active in {self:?}");
        }
        self.inner
            .uniforms
            .borrow_mut()
            .insert(name.to_string(), loc);
        loc
    }

    /// Sets a `float` uniform of the bound program.
    pub fn set_f32(&self, name: &str, v: f32) {
        // SAFETY: location from this program; a None location is ignored by glow/GL.
        unsafe { self.inner.gl.uniform_1_f32(self.location(name).as_ref(), v) }
    }

    /// Sets an `int` or `sampler*` uniform of the bound program.
    pub fn set_i32(&self, name: &str, v: i32) {
        // SAFETY: as in set_f32.
        unsafe { self.inner.gl.uniform_1_i32(self.location(name).as_ref(), v) }
    }

    /// Sets a `bool` uniform (GLSL bools are set as ints).
    pub fn set_bool(&self, name: &str, v: bool) {
        self.set_i32(name, v as i32)
    }

    /// Sets a `vec2` uniform.
    pub fn set_vec2(&self, name: &str, v: Vec2) {
        // SAFETY: as in set_f32.
        unsafe {
            self.inner
                .gl
                .uniform_2_f32(self.location(name).as_ref(), v.x, v.y)
        }
    }

    /// Sets a `vec3` uniform.
    pub fn set_vec3(&self, name: &str, v: Vec3) {
        // SAFETY: as in set_f32.
        unsafe {
            self.inner
                .gl
                .uniform_3_f32(self.location(name).as_ref(), v.x, v.y, v.z)
        }
    }

    /// Sets a `vec4` uniform.
    pub fn set_vec4(&self, name: &str, v: Vec4) {
        // SAFETY: as in set_f32.
        unsafe {
            self.inner
                .gl
                .uniform_4_f32(self.location(name).as_ref(), v.x, v.y, v.z, v.w)
        }
    }

    /// Sets a `mat3` uniform (column-major, as glam stores it).
    pub fn set_mat3(&self, name: &str, m: &Mat3) {
        // SAFETY: as in set_f32.
        unsafe {
            self.inner.gl.uniform_matrix_3_f32_slice(
                self.location(name).as_ref(),
                false,
                &m.to_cols_array(),
            )
        }
    }

    /// Sets a `mat4` uniform (column-major, as glam stores it).
    pub fn set_mat4(&self, name: &str, m: &Mat4) {
        // SAFETY: as in set_f32.
        unsafe {
            self.inner.gl.uniform_matrix_4_f32_slice(
                self.location(name).as_ref(),
                false,
                &m.to_cols_array(),
            )
        }
    }
}

fn link(
    gl: &glow::Context,
    stages: &[(ShaderStage, Source)],
) -> Result<glow::Program, ShaderError> {
    // SAFETY: every object created here is either attached to the returned program or deleted.
    unsafe {
        let program = gl
            .create_program()
            .map_err(GlError::creating(GlObject::Program))?;
        let mut compiled = Vec::with_capacity(stages.len());
        let cleanup = |compiled: &[glow::Shader]| {
            for s in compiled {
                gl.delete_shader(*s);
            }
            gl.delete_program(program);
        };
        for (stage, source) in stages {
            let text = match source.text() {
                Ok(t) => t,
                Err(e) => {
                    cleanup(&compiled);
                    return Err(e);
                }
            };
            let shader = match gl.create_shader(stage.gl_enum()) {
                Ok(s) => s,
                Err(reason) => {
                    cleanup(&compiled);
                    return Err(GlError::creating(GlObject::Shader)(reason).into());
                }
            };
            compiled.push(shader);
            gl.shader_source(shader, &text);
            gl.compile_shader(shader);
            if !gl.get_shader_compile_status(shader) {
                let log = gl.get_shader_info_log(shader);
                cleanup(&compiled);
                return Err(ShaderError::Compile {
                    file: source.label(),
                    diagnostics: parse_log(&log),
                    log,
                });
            }
            gl.attach_shader(program, shader);
        }
        gl.link_program(program);
        let ok = gl.get_program_link_status(program);
        let log = gl.get_program_info_log(program);
        for s in &compiled {
            gl.detach_shader(program, *s);
            gl.delete_shader(*s);
        }
        if !ok {
            gl.delete_program(program);
            let files = stages
                .iter()
                .map(|(_, s)| s.label())
                .collect::<Vec<_>>()
                .join(", ");
            return Err(ShaderError::Link { files, log });
        }
        Ok(program)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesa_log_lines_keep_line_and_column() {
        let d = parse_log("0:12(5): error: `foo' undeclared");
        assert_eq!(
            d,
            vec![Diagnostic {
                line: Some(12),
                column: Some(5),
                message: "error: `foo' undeclared".into()
            }]
        );
    }

    #[test]
    fn nvidia_and_amd_logs_keep_line() {
        let d = parse_log(
            "0(7) : error C1008: undefined variable \"x\"\nERROR: 0:3: 'y' : undeclared identifier",
        );
        assert_eq!(d[0].line, Some(7));
        assert_eq!(d[0].message, "error C1008: undefined variable \"x\"");
        assert_eq!(d[1].line, Some(3));
        assert_eq!(d[1].message, "'y' : undeclared identifier");
    }

    #[test]
    fn unknown_lines_are_kept_without_position() {
        let d = parse_log("something odd happened");
        assert_eq!(d[0].line, None);
        assert_eq!(d[0].message, "something odd happened");
    }

    #[test]
    fn compile_errors_print_file_and_line() {
        let e = ShaderError::Compile {
            file: "shaders/x/a.frag".into(),
            diagnostics: parse_log("0:4(10): error: syntax error, unexpected '}'"),
            log: String::new(),
        };
        assert_eq!(
            e.to_string(),
            "shaders/x/a.frag:4:10: error: syntax error, unexpected '}'"
        );
    }

    #[test]
    fn stages_follow_extensions() {
        assert_eq!(
            ShaderStage::from_path(Path::new("a/b.vert")),
            Some(ShaderStage::Vertex)
        );
        assert_eq!(
            ShaderStage::from_path(Path::new("b.geom")),
            Some(ShaderStage::Geometry)
        );
        assert_eq!(
            ShaderStage::from_path(Path::new("b.frag")),
            Some(ShaderStage::Fragment)
        );
        assert_eq!(ShaderStage::from_path(Path::new("b.glsl")), None);
    }

    #[test]
    fn a_named_stage_wins_over_the_extension() {
        let shared = ShaderStage::Geometry.file("vjezba8c/lighting.glsl");
        assert_eq!(shared.path(), "vjezba8c/lighting.glsl");
        assert_eq!(shared.stage(), Some(ShaderStage::Geometry));
        assert_eq!(
            ShaderStage::Vertex.file("x/odd.frag").stage(),
            Some(ShaderStage::Vertex)
        );
        assert_eq!(
            ShaderSource::from("x/a.frag"),
            ShaderSource::file("x/a.frag")
        );
        assert_eq!(
            ShaderSource::from("x/a.frag").stage(),
            Some(ShaderStage::Fragment)
        );
        assert_eq!(ShaderSource::from("x/lighting.glsl").stage(), None);
    }

    #[test]
    fn a_shared_file_in_another_stage_reports_its_own_path_and_line() {
        // Each file is its own shader object, so the driver's line numbers count from the shared
        // file's first line whatever stage it is compiled as (Mesa's geometry-stage log here).
        let e = ShaderError::Compile {
            file: "shaders/vjezba8c/lighting.glsl".into(),
            diagnostics: parse_log(
                "0:57(14): error: `nromal' undeclared\n0:57(5): error: operands to arithmetic operators must be numeric",
            ),
            log: String::new(),
        };
        assert_eq!(
            e.to_string(),
            "shaders/vjezba8c/lighting.glsl:57:14: error: `nromal' undeclared\n\
             shaders/vjezba8c/lighting.glsl:57:5: error: operands to arithmetic operators must be numeric"
        );
    }

    #[test]
    fn an_unknown_extension_says_how_to_name_the_stage() {
        let e = ShaderError::UnknownStage {
            file: PathBuf::from("shaders/x/lighting.glsl"),
        };
        let text = e.to_string();
        assert!(text.starts_with("shaders/x/lighting.glsl: "), "{text}");
        assert!(text.contains("ShaderStage::Fragment.file"), "{text}");
    }
}
