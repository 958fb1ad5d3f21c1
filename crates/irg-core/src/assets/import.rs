//! Model import through russimp (assimp) into plain CPU data that we own.
//!
//! Conventions every consumer relies on:
//! - Post-processing is the template's set: triangulate, join identical vertices, sort by
//!   primitive type, compute the tangent space. Assimp is **not** asked to generate normals: a
//!   file without `vn` lines gives a mesh with empty [`MeshData::normals`], and the lab computes
//!   vertex normals by formula 8.1 of the manual (averaged face normals, `vjezba8c::vertex_normals`,
//!   given to a `Mesh` as its `NormalFormula`), which is what lab 8 teaches. For the same reason
//!   tangents exist only when the file has both normals and uvs.
//! - UVs are **not** flipped: they keep the OBJ convention, `v` pointing up with the origin at
//!   the bottom-left of the image. Textures are therefore uploaded with their rows flipped, so
//!   that texture row 0 is the bottom row of the image file, and `texture(sampler, uv)` needs no
//!   `1 - v`.
//! - Texture paths from `.mtl` files are resolved by [`resolve_texture_path`] relative to the
//!   model's folder; a texture whose file is missing is left out and reported in
//!   [`ModelData::warnings`], so the model still renders with its material colour.
//! - No file makes the import panic, hang or crash: russimp's panics are caught and silenced
//!   ([`ImportError::ImporterFailed`]), the PLY and MTL shapes that crash assimp 5.2 are refused
//!   before it reads them ([`ImportError::Damaged`]), and non-finite positions are an error.
//!   `tests/corpus.rs` holds this over a generated corpus of broken files.

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Component, Path, PathBuf};
use std::sync::{Mutex, Once};

use glam::{Vec2, Vec3};
use russimp::material::{Material, PropertyTypeInfo, TextureType};
use russimp::mesh::{Mesh, PrimitiveType};
use russimp::scene::{PostProcess, Scene};

/// Assimp 5.2 keeps the last error message in a process-wide string, so two imports on different
/// threads (parallel tests, a loader thread) would race on it; imports are serialised instead.
static IMPORT_LOCK: Mutex<()> = Mutex::new(());

/// Why a model could not be imported. Every message names the file and says what to do.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    /// Nothing exists at the path.
    #[error(
        "model file not found: {path} (check the file name and folder, or pass an absolute path)"
    )]
    NotFound {
        /// The absolute path that was tried.
        path: PathBuf,
    },
    /// The path exists but cannot be read (a folder, no permission).
    #[error("cannot read model file {path}: {source} (it must be a readable file)")]
    Unreadable {
        /// The absolute path that was tried.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: std::io::Error,
    },
    /// Assimp takes paths as UTF-8 strings.
    #[error(
        "model path {path} is not valid UTF-8; rename the file or folder so assimp can open it"
    )]
    NonUtf8Path {
        /// The path as given.
        path: PathBuf,
    },
    /// A zero-byte file, typically a failed download or export.
    #[error("model file {path} is empty (0 bytes); export or download it again")]
    Empty {
        /// The absolute path of the file.
        path: PathBuf,
    },
    /// Assimp rejected the file.
    #[error("{path} is not a model assimp can read: {message} (check the format and extension)")]
    NotAModel {
        /// The absolute path of the file.
        path: PathBuf,
        /// Assimp's own message.
        message: String,
    },
    /// The importer itself broke down on the file (russimp panics on names that are not UTF-8,
    /// for example); the panic is caught and silenced, this is what the user sees instead.
    #[error("the model importer (assimp/russimp) failed on {path}: {detail}")]
    ImporterFailed {
        /// The absolute path of the file.
        path: PathBuf,
        /// What went wrong and what to do, from the importer's own words.
        detail: String,
    },
    /// The file's structure contradicts itself (a header announces more data than follows, or a
    /// header ends early); assimp 5.2 would hang or crash on it, so it never gets the file.
    #[error("{path} is damaged or truncated: {reason}; export or download it again")]
    Damaged {
        /// The absolute path of the file.
        path: PathBuf,
        /// What is wrong, in the file's own terms.
        reason: String,
    },
    /// The file parsed but holds no triangles (no faces, or only points and lines).
    #[error(
        "{path} has no triangles: a model needs `f` faces with three or more vertices \
         (points and lines are skipped)"
    )]
    NoTriangles {
        /// The absolute path of the file.
        path: PathBuf,
    },
    /// A position is NaN or infinite, which would poison bounding boxes and normalisation.
    #[error(
        "{path}: vertex {vertex} of mesh '{mesh}' has a coordinate that is not a finite number \
         ({value}); fix that `v` line in the file"
    )]
    NonFinite {
        /// The absolute path of the file.
        path: PathBuf,
        /// The mesh name.
        mesh: String,
        /// Index of the vertex after import (assimp merges and reorders vertices).
        vertex: usize,
        /// The offending position.
        value: Vec3,
    },
    /// More vertices than a `u32` index buffer can address.
    #[error(
        "{path}: mesh '{mesh}' has {count} vertices, more than 32-bit indices can address; \
         split the mesh"
    )]
    TooManyVertices {
        /// The absolute path of the file.
        path: PathBuf,
        /// The mesh name.
        mesh: String,
        /// Its vertex count.
        count: usize,
    },
}

/// Which map of a material a texture file is, as far as assimp distinguishes them.
///
/// OBJ/MTL keywords as assimp 5.2 maps them (verified by this module's tests): `map_Kd` ->
/// `Diffuse`, `map_Ks` -> `Specular`, `map_Ka` -> `Ambient`, `map_Ke` -> `Emissive`,
/// `map_bump`/`bump` -> `Height`, `norm`/`map_Kn` -> `Normals`, `map_Ns` -> `Shininess`,
/// `map_d` -> `Opacity`, `disp` -> `Displacement`, `refl` -> `Reflection`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TextureKind {
    /// Diffuse colour (`map_Kd`).
    Diffuse,
    /// Specular colour (`map_Ks`).
    Specular,
    /// Ambient colour (`map_Ka`); the generated robot head keeps its ambient occlusion here.
    Ambient,
    /// Emitted colour (`map_Ke`).
    Emissive,
    /// Height or bump map (`map_bump`, `bump`).
    Height,
    /// Tangent-space normal map (`norm`, `map_Kn`).
    Normals,
    /// Glossiness / specular exponent (`map_Ns`).
    Shininess,
    /// Opacity (`map_d`).
    Opacity,
    /// Displacement (`disp`).
    Displacement,
    /// Precomputed lighting.
    Lightmap,
    /// Reflection (`refl`).
    Reflection,
    /// PBR base colour.
    BaseColor,
    /// PBR ambient occlusion.
    AmbientOcclusion,
    /// PBR roughness.
    Roughness,
    /// PBR metalness.
    Metalness,
    /// Anything else assimp reports.
    Unknown,
}

impl TextureKind {
    fn from_assimp(kind: &TextureType) -> Self {
        match kind {
            TextureType::Diffuse => Self::Diffuse,
            TextureType::Specular => Self::Specular,
            TextureType::Ambient => Self::Ambient,
            TextureType::Emissive | TextureType::EmissionColor => Self::Emissive,
            TextureType::Height => Self::Height,
            TextureType::Normals | TextureType::NormalCamera => Self::Normals,
            TextureType::Shininess => Self::Shininess,
            TextureType::Opacity => Self::Opacity,
            TextureType::Displacement => Self::Displacement,
            TextureType::LightMap => Self::Lightmap,
            TextureType::Reflection => Self::Reflection,
            TextureType::BaseColor => Self::BaseColor,
            TextureType::AmbientOcclusion => Self::AmbientOcclusion,
            TextureType::Roughness => Self::Roughness,
            TextureType::Metalness => Self::Metalness,
            _ => Self::Unknown,
        }
    }
}

/// Phong material parameters of one `.mtl` entry, with resolved texture paths.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialData {
    /// `newmtl` name.
    pub name: String,
    /// `Ka`.
    pub ambient: Vec3,
    /// `Kd`.
    pub diffuse: Vec3,
    /// `Ks`.
    pub specular: Vec3,
    /// `Ke`.
    pub emissive: Vec3,
    /// `Ns`, the Phong exponent.
    pub shininess: f32,
    /// Texture files that exist, in the order the file lists them.
    pub textures: Vec<(TextureKind, PathBuf)>,
}

impl MaterialData {
    /// The first texture of `kind`, if the material has one whose file exists.
    pub fn texture(&self, kind: TextureKind) -> Option<&Path> {
        self.textures
            .iter()
            .find(|(k, _)| *k == kind)
            .map(|(_, p)| p.as_path())
    }
}

impl Default for MaterialData {
    /// A neutral grey Phong material, used when a model has none: a little ambient so unlit sides
    /// are not black, and a moderate highlight.
    fn default() -> Self {
        Self {
            name: "default".to_owned(),
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::splat(0.6),
            specular: Vec3::splat(0.3),
            emissive: Vec3::ZERO,
            shininess: 32.0,
            textures: Vec::new(),
        }
    }
}

/// One triangle mesh. All per-vertex arrays have `positions.len()` entries or are empty.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshData {
    /// Mesh (OBJ object or group) name; may be empty.
    pub name: String,
    /// Vertex positions, all finite.
    pub positions: Vec<Vec3>,
    /// Normals from the file; empty when it has none (a lab computes them with formula 8.1).
    pub normals: Vec<Vec3>,
    /// First UV channel, OBJ convention (not flipped); empty when none.
    pub uvs: Vec<Vec2>,
    /// Tangents; empty unless the file has normals and uvs.
    pub tangents: Vec<Vec3>,
    /// Bitangents; empty exactly when `tangents` is.
    pub bitangents: Vec<Vec3>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// Index into [`ModelData::materials`].
    pub material_index: usize,
}

impl MeshData {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// A whole imported file.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelData {
    /// The absolute path the model was read from.
    pub path: PathBuf,
    /// Triangle meshes; never empty.
    pub meshes: Vec<MeshData>,
    /// Materials; never empty (a [`MaterialData::default`] stands in when the file has none).
    pub materials: Vec<MaterialData>,
    /// Things that were skipped or not found; the model is still usable.
    pub warnings: Vec<String>,
}

/// Imports the model at `path` (any format assimp reads; the labs use OBJ).
pub fn load_model(path: &Path) -> Result<ModelData, ImportError> {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let meta = match std::fs::metadata(&abs) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            return Err(ImportError::NotFound { path: abs })
        }
        Err(source) => return Err(ImportError::Unreadable { path: abs, source }),
    };
    if !meta.is_file() {
        let source = std::io::Error::other("it is a folder, not a file");
        return Err(ImportError::Unreadable { path: abs, source });
    }
    if meta.len() == 0 {
        return Err(ImportError::Empty { path: abs });
    }
    let Some(path_str) = abs.to_str() else {
        return Err(ImportError::NonUtf8Path { path: abs });
    };
    if let Err(reason) = precheck(&abs) {
        return Err(ImportError::Damaged { path: abs, reason });
    }
    let scene = match read_scene(path_str) {
        Ok(scene) => scene,
        // Validation words "no faces" as a broken scene; to the user it is a model without
        // triangles, as it was before validation ran.
        Err(SceneError::Rejected(message)) if message.contains("mNumMeshes is 0") => {
            return Err(ImportError::NoTriangles { path: abs })
        }
        Err(SceneError::Rejected(message)) => {
            return Err(ImportError::NotAModel { path: abs, message })
        }
        Err(SceneError::Panicked(detail)) => {
            return Err(ImportError::ImporterFailed { path: abs, detail })
        }
    };

    let model_dir = abs.parent().unwrap_or(Path::new("")).to_path_buf();
    let mut warnings = Vec::new();
    let mut materials: Vec<MaterialData> = scene
        .materials
        .iter()
        .map(|m| convert_material(m, &model_dir, &mut warnings))
        .collect();
    if materials.is_empty() {
        materials.push(MaterialData::default());
    }
    let mut meshes = Vec::new();
    for mesh in &scene.meshes {
        if let Some(mut data) = convert_mesh(mesh, &abs, &mut warnings)? {
            if data.material_index >= materials.len() {
                warnings.push(format!(
                    "mesh '{}' refers to material {} that does not exist; using the first one",
                    data.name, data.material_index
                ));
                data.material_index = 0;
            }
            meshes.push(data);
        }
    }
    if meshes.is_empty() {
        return Err(ImportError::NoTriangles { path: abs });
    }
    for w in &warnings {
        log::warn!("{}: {w}", abs.display());
    }
    Ok(ModelData {
        path: abs,
        meshes,
        materials,
        warnings,
    })
}

/// Why [`read_scene`] produced no scene.
enum SceneError {
    /// Assimp's own error message.
    Rejected(String),
    /// russimp panicked while converting assimp's data; the panic's message.
    Panicked(String),
}

thread_local! {
    /// Set while this thread is inside [`read_scene`]: a panic there is caught and reported as an
    /// error, so the default hook's "thread panicked at ...russimp..." would only confuse.
    static IMPORTING: Cell<bool> = const { Cell::new(false) };
}

/// Chains a hook in front of whatever hook the program has, once per process. It keeps quiet
/// only on a thread that is inside an import, so every other panic is reported as before.
fn install_quiet_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if !IMPORTING.with(Cell::get) {
                previous(info);
            }
        }));
    });
}

/// Marks the current thread as importing until dropped, also when the import unwinds.
struct Importing;

impl Importing {
    fn enter() -> Self {
        IMPORTING.with(|flag| flag.set(true));
        Self
    }
}

impl Drop for Importing {
    fn drop(&mut self) {
        IMPORTING.with(|flag| flag.set(false));
    }
}

/// Runs assimp under the import lock. russimp 3.2 unwraps internally (every name must be UTF-8,
/// a `*` texture name must be a number), so its panics are caught, silenced and returned.
fn read_scene(path: &str) -> Result<Scene, SceneError> {
    install_quiet_hook();
    let _guard = IMPORT_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    // Validation runs before the other steps and rejects faces whose indices lie outside the
    // mesh, which the post-processing would otherwise read out of bounds.
    let flags = vec![
        PostProcess::ValidateDataStructure,
        PostProcess::Triangulate,
        PostProcess::JoinIdenticalVertices,
        PostProcess::SortByPrimitiveType,
        PostProcess::CalculateTangentSpace,
    ];
    let outcome = {
        let _importing = Importing::enter();
        panic::catch_unwind(AssertUnwindSafe(|| Scene::from_file(path, flags)))
    };
    match outcome {
        Ok(Ok(scene)) => Ok(scene),
        Ok(Err(e)) => Err(SceneError::Rejected(e.to_string())),
        Err(payload) => Err(SceneError::Panicked(panic_detail(payload.as_ref()))),
    }
}

/// A panic's message as one line, for [`ImportError::ImporterFailed`].
fn panic_detail(payload: &(dyn std::any::Any + Send)) -> String {
    let text = payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "it stopped without a message".to_owned());
    let first = text.lines().next().unwrap_or_default();
    if first.contains("Utf8Error") {
        "a name in the file (mesh, material or texture) is not UTF-8 text; save the model \
         again with plain ASCII names"
            .to_owned()
    } else {
        format!("it stopped with \"{first}\"; the file is probably damaged, export it again")
    }
}

/// Checks what assimp 5.2 cannot survive before it sees the file, since a crash or a hang in its
/// C++ cannot be caught. Its PLY reader loops forever on a header without `end_header` and aborts
/// the process on a body shorter than the header announces or on a face of no corners, so PLY
/// files (by extension or by their `ply` magic) are walked here first. Its MTL reader writes
/// through a null material on a line before the first `newmtl`, so the material files an OBJ
/// names are read for that. The labs' models are small, so reading them twice costs nothing.
fn precheck(path: &Path) -> Result<(), String> {
    let extension = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    // A read error is left to assimp, which reports it with its own words.
    let Ok(bytes) = std::fs::read(path) else {
        return Ok(());
    };
    let starts_as_ply = bytes.len() > 3 && bytes[..3] == *b"ply" && bytes[3].is_ascii_whitespace();
    if extension.as_deref() == Some("ply") || starts_as_ply {
        return ply::check(&bytes);
    }
    if extension.as_deref() == Some("obj") {
        let dir = path.parent().unwrap_or(Path::new(""));
        for mtl in material_files(&bytes, dir, path) {
            if let Ok(text) = std::fs::read(&mtl) {
                check_mtl(&text)
                    .map_err(|reason| format!("its material file {}: {reason}", mtl.display()))?;
            }
        }
    }
    Ok(())
}

/// The `.mtl` files assimp may open for an OBJ: those its `mtllib` lines name (the whole rest of
/// the line, and each word of it), and the one named like the model.
fn material_files(obj: &[u8], dir: &Path, model: &Path) -> Vec<PathBuf> {
    let mut files = vec![model.with_extension("mtl")];
    for line in obj.split(|&b| b == b'\n') {
        let line = String::from_utf8_lossy(line);
        let Some(rest) = line.trim_start().strip_prefix("mtllib") else {
            continue;
        };
        let rest = rest.trim();
        files.push(dir.join(rest));
        files.extend(rest.split_whitespace().map(|word| dir.join(word)));
    }
    files.retain(|f| f.is_file());
    files.dedup();
    files
}

/// Rejects any statement before the first `newmtl`: assimp 5.2 dispatches on a line's first
/// letter and writes through its current material, which is null until a `newmtl` (a texture line,
/// or random text starting with `m`, `b`, `d`... crashes it). Lines end where assimp ends them.
fn check_mtl(text: &[u8]) -> Result<(), String> {
    for line in text.split(|&b| matches!(b, b'\n' | b'\r' | b'\0' | b'\x0c')) {
        let line = String::from_utf8_lossy(line);
        let line = line.trim();
        if line.starts_with("newmtl") {
            return Ok(());
        }
        if !line.is_empty() && !line.starts_with('#') {
            let shown: String = line.chars().take(40).collect();
            return Err(format!("`{shown}` comes before the first `newmtl`"));
        }
    }
    Ok(())
}

fn to_vec3(v: &russimp::Vector3D) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// Whether `count` vertices can all be named by a `u32` index.
fn fits_u32_indices(count: usize) -> bool {
    u32::try_from(count).is_ok()
}

fn convert_mesh(
    mesh: &Mesh,
    path: &Path,
    warnings: &mut Vec<String>,
) -> Result<Option<MeshData>, ImportError> {
    if mesh.primitive_types & PrimitiveType::Triangle as u32 == 0 {
        warnings.push(format!(
            "mesh '{}' has only points or lines ({} primitives); skipped",
            mesh.name,
            mesh.faces.len()
        ));
        return Ok(None);
    }
    let count = mesh.vertices.len();
    if !fits_u32_indices(count) {
        return Err(ImportError::TooManyVertices {
            path: path.to_path_buf(),
            mesh: mesh.name.clone(),
            count,
        });
    }
    let positions: Vec<Vec3> = mesh.vertices.iter().map(to_vec3).collect();
    if let Some((vertex, value)) = positions.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(ImportError::NonFinite {
            path: path.to_path_buf(),
            mesh: mesh.name.clone(),
            vertex,
            value: *value,
        });
    }
    let mut indices = Vec::with_capacity(mesh.faces.len() * 3);
    let mut dropped = 0usize;
    for face in &mesh.faces {
        let valid = face.0.len() == 3 && face.0.iter().all(|&i| (i as usize) < count);
        if valid {
            indices.extend_from_slice(&face.0);
        } else {
            dropped += 1;
        }
    }
    if dropped > 0 {
        warnings.push(format!(
            "mesh '{}': {dropped} faces that are not valid triangles were skipped",
            mesh.name
        ));
    }
    if indices.is_empty() {
        return Ok(None);
    }
    let uvs = match mesh.texture_coords.first() {
        Some(Some(coords)) => coords.iter().map(|t| Vec2::new(t.x, t.y)).collect(),
        _ => Vec::new(),
    };
    // Per-vertex arrays of the wrong length would index out of bounds in the GL upload.
    let per_vertex = |v: &[russimp::Vector3D]| -> Vec<Vec3> {
        if v.len() == count {
            v.iter().map(to_vec3).collect()
        } else {
            Vec::new()
        }
    };
    let tangents = per_vertex(&mesh.tangents);
    let bitangents = if tangents.is_empty() {
        Vec::new()
    } else {
        per_vertex(&mesh.bitangents)
    };
    Ok(Some(MeshData {
        name: mesh.name.clone(),
        positions,
        normals: per_vertex(&mesh.normals),
        uvs,
        tangents: if bitangents.is_empty() {
            Vec::new()
        } else {
            tangents
        },
        bitangents,
        indices,
        material_index: mesh.material_index as usize,
    }))
}

fn convert_material(
    material: &Material,
    model_dir: &Path,
    warnings: &mut Vec<String>,
) -> MaterialData {
    let mut data = MaterialData::default();
    let mut raw_textures = Vec::new();
    for prop in &material.properties {
        match (prop.key.as_str(), &prop.data) {
            ("?mat.name", PropertyTypeInfo::String(name)) => data.name = name.clone(),
            ("$clr.ambient", PropertyTypeInfo::FloatArray(c)) => set_colour(&mut data.ambient, c),
            ("$clr.diffuse", PropertyTypeInfo::FloatArray(c)) => set_colour(&mut data.diffuse, c),
            ("$clr.specular", PropertyTypeInfo::FloatArray(c)) => set_colour(&mut data.specular, c),
            ("$clr.emissive", PropertyTypeInfo::FloatArray(c)) => set_colour(&mut data.emissive, c),
            ("$mat.shininess", PropertyTypeInfo::FloatArray(s)) => {
                if let Some(&s) = s.first() {
                    data.shininess = s;
                }
            }
            ("$tex.file", PropertyTypeInfo::String(file)) => {
                raw_textures.push((TextureKind::from_assimp(&prop.semantic), file.clone()));
            }
            _ => {}
        }
    }
    for (kind, raw) in raw_textures {
        if raw.starts_with('*') {
            warnings.push(format!(
                "material '{}': embedded texture {raw} ({kind:?}) is not supported; skipped",
                data.name
            ));
            continue;
        }
        let resolved = resolve_texture_path(model_dir, &raw);
        if resolved.is_file() {
            data.textures.push((kind, resolved));
        } else {
            warnings.push(format!(
                "material '{}': {kind:?} texture '{raw}' not found at {}; \
                 the material colour is used instead",
                data.name,
                resolved.display()
            ));
        }
    }
    data
}

fn set_colour(target: &mut Vec3, c: &[f32]) {
    if let [r, g, b, ..] = c {
        *target = Vec3::new(*r, *g, *b);
    }
}

/// Turns a texture path as written in a `.mtl` file into a path on this system.
///
/// Relative paths are taken relative to `model_dir`. Backslashes are treated as separators, and a
/// run of them counts as one, because files exported on Windows write `textures\_Diffuse.png` and
/// the course's `glava.mtl` even `textures\\_Diffuse.png`. `./` and `.\` prefixes are dropped,
/// surrounding whitespace is ignored, and absolute paths are kept. (A real backslash inside a
/// Linux file name is thereby not supported; no model in the course has one.)
pub fn resolve_texture_path(model_dir: &Path, raw: &str) -> PathBuf {
    let normalised = raw.trim().replace('\\', "/");
    let cleaned: PathBuf = Path::new(&normalised)
        .components()
        .filter(|c| !matches!(c, Component::CurDir))
        .collect();
    let resolved = if cleaned.is_absolute() {
        cleaned
    } else {
        model_dir.join(cleaned)
    };
    if resolved.exists() {
        return resolved;
    }
    // Exporters write absolute paths of the author's machine (`C:\Users\...\tex.png`): when the
    // path as written is not there, the file beside the model (or in its textures/) is meant.
    let beside = resolved
        .file_name()
        .map(|name| [model_dir.join(name), model_dir.join("textures").join(name)]);
    beside
        .into_iter()
        .flatten()
        .find(|p| p.exists())
        .unwrap_or(resolved)
}

/// A structural walk of a PLY file: the header, then exactly the data it announces. Values are
/// not interpreted beyond list lengths; assimp reads them once the shape is known to be sound.
mod ply {
    /// How one property is stored.
    #[derive(Clone, Copy)]
    enum Property {
        /// A number of this many bytes.
        Scalar(usize),
        /// A length of `len` bytes, then that many numbers of `item` bytes.
        List { len: usize, item: usize },
    }

    struct Element {
        name: String,
        count: u64,
        properties: Vec<Property>,
    }

    #[derive(Clone, Copy, PartialEq)]
    enum Format {
        Ascii,
        Binary { little_endian: bool },
    }

    fn scalar_size(kind: &str) -> Option<usize> {
        Some(match kind {
            "char" | "uchar" | "int8" | "uint8" => 1,
            "short" | "ushort" | "int16" | "uint16" => 2,
            "int" | "uint" | "float" | "int32" | "uint32" | "float32" => 4,
            "double" | "float64" => 8,
            _ => return None,
        })
    }

    /// The header's format and elements, and where the body starts.
    fn header(bytes: &[u8]) -> Result<(Format, Vec<Element>, usize), String> {
        let mut format = None;
        let mut elements: Vec<Element> = Vec::new();
        let mut pos = 0;
        let mut first = true;
        loop {
            let Some(end) = bytes[pos..].iter().position(|&b| b == b'\n') else {
                return Err("the header has no `end_header` line".to_owned());
            };
            let line = String::from_utf8_lossy(&bytes[pos..pos + end]);
            pos += end + 1;
            let words: Vec<&str> = line.split_whitespace().collect();
            if first {
                if words != ["ply"] {
                    return Err("the first line is not `ply`".to_owned());
                }
                first = false;
                continue;
            }
            match words.as_slice() {
                [] | ["comment", ..] | ["obj_info", ..] => {}
                ["end_header"] => break,
                ["format", kind, _version] => {
                    format = Some(match *kind {
                        "ascii" => Format::Ascii,
                        "binary_little_endian" => Format::Binary {
                            little_endian: true,
                        },
                        "binary_big_endian" => Format::Binary {
                            little_endian: false,
                        },
                        other => return Err(format!("unknown format `{other}`")),
                    });
                }
                ["element", name, count] => {
                    let count = count
                        .parse()
                        .map_err(|_| format!("element `{name}` has the count `{count}`"))?;
                    elements.push(Element {
                        name: (*name).to_owned(),
                        count,
                        properties: Vec::new(),
                    });
                }
                ["property", rest @ ..] => {
                    let Some(element) = elements.last_mut() else {
                        return Err("a property comes before any element".to_owned());
                    };
                    let property = match rest {
                        ["list", len, item, _name] => match (scalar_size(len), scalar_size(item)) {
                            (Some(len), Some(item)) => Property::List { len, item },
                            _ => {
                                return Err(format!("the list property `{line}` has unknown types"))
                            }
                        },
                        [kind, _name] => {
                            Property::Scalar(scalar_size(kind).ok_or_else(|| {
                                format!("the property `{line}` has an unknown type")
                            })?)
                        }
                        _ => return Err(format!("the header line `{line}` is not a property")),
                    };
                    element.properties.push(property);
                }
                _ => return Err(format!("the header line `{}` is not PLY", line.trim())),
            }
        }
        let format = format.ok_or("the header has no `format` line")?;
        Ok((format, elements, pos))
    }

    fn short(element: &Element, index: u64) -> String {
        format!(
            "the header announces {} `{}` elements but the data ends at number {}",
            element.count, element.name, index
        )
    }

    /// Walks the body of a binary file.
    fn binary(body: &[u8], little_endian: bool, elements: &[Element]) -> Result<(), String> {
        let mut pos = 0usize;
        for element in elements {
            let fixed: Option<usize> = element
                .properties
                .iter()
                .map(|p| match p {
                    Property::Scalar(size) => Some(*size),
                    Property::List { .. } => None,
                })
                .sum();
            if let Some(size) = fixed {
                // All scalars: one multiplication, so a huge count costs nothing.
                let need = u64::try_from(size)
                    .ok()
                    .and_then(|s| s.checked_mul(element.count))
                    .and_then(|n| usize::try_from(n).ok())
                    .and_then(|n| n.checked_add(pos));
                match need {
                    Some(end) if end <= body.len() => pos = end,
                    _ => {
                        let done = body.len().saturating_sub(pos) / size.max(1);
                        return Err(short(element, done as u64));
                    }
                }
                continue;
            }
            for index in 0..element.count {
                for property in &element.properties {
                    let size = match *property {
                        Property::Scalar(size) => size,
                        Property::List { len, item } => {
                            let Some(raw) = body.get(pos..pos + len) else {
                                return Err(short(element, index));
                            };
                            let n = unsigned(raw, little_endian)
                                .filter(|&n| n > 0 || element.name != "face")
                                .ok_or_else(|| {
                                    format!(
                                        "`{}` {index} has a negative or zero length",
                                        element.name
                                    )
                                })?;
                            let items = usize::try_from(n)
                                .ok()
                                .and_then(|n| n.checked_mul(item))
                                .ok_or_else(|| short(element, index))?;
                            len + items
                        }
                    };
                    pos = match pos.checked_add(size) {
                        Some(end) if end <= body.len() => end,
                        _ => return Err(short(element, index)),
                    };
                }
            }
        }
        Ok(())
    }

    /// A list length as stored: 1, 2 or 4 bytes. `None` for a negative 4-byte signed length,
    /// which the PLY types allow to be written.
    fn unsigned(raw: &[u8], little_endian: bool) -> Option<u64> {
        let mut value: u64 = 0;
        let ordered: Vec<u8> = if little_endian {
            raw.iter().rev().copied().collect()
        } else {
            raw.to_vec()
        };
        for b in ordered {
            value = (value << 8) | u64::from(b);
        }
        if raw.len() >= 4 && value > i32::MAX as u64 {
            return None;
        }
        Some(value)
    }

    /// Walks the body of an ASCII file: every announced number must be there and be a number.
    fn ascii(body: &[u8], elements: &[Element]) -> Result<(), String> {
        let text = String::from_utf8_lossy(body);
        let mut words = text.split_ascii_whitespace();
        // An element without properties holds no words, however many it announces.
        for element in elements.iter().filter(|e| !e.properties.is_empty()) {
            for index in 0..element.count {
                for property in &element.properties {
                    let mut number = || -> Result<f64, String> {
                        let word = words.next().ok_or_else(|| short(element, index))?;
                        word.parse::<f64>().map_err(|_| {
                            format!("`{word}` in a `{}` element is not a number", element.name)
                        })
                    };
                    match property {
                        Property::Scalar(_) => {
                            number()?;
                        }
                        Property::List { .. } => {
                            let n = number()?;
                            // A face of no corners trips an assertion in assimp's triangulation,
                            // which aborts the process.
                            let least = if element.name == "face" { 1.0 } else { 0.0 };
                            if !(n >= least && n.fract() == 0.0 && n <= u32::MAX as f64) {
                                return Err(format!(
                                    "`{}` {index} has a list of length {n}",
                                    element.name
                                ));
                            }
                            for _ in 0..n as u64 {
                                number()?;
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// Whether `bytes` is a PLY file whose body holds what its header announces.
    pub(super) fn check(bytes: &[u8]) -> Result<(), String> {
        let (format, elements, start) = header(bytes)?;
        let body = &bytes[start..];
        match format {
            Format::Ascii => ascii(body, &elements),
            Format::Binary { little_endian } => binary(body, little_endian, &elements),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh folder per test so parallel tests never share files; removed when dropped, also
    /// when the test panics.
    struct TempDir(tempfile::TempDir);

    impl TempDir {
        fn new(tag: &str) -> Self {
            let dir = tempfile::Builder::new()
                .prefix(&format!("irg-import-{tag}-"))
                .tempdir()
                .unwrap();
            Self(dir)
        }

        fn path(&self) -> &Path {
            self.0.path()
        }

        fn write(&self, name: &str, text: &str) -> PathBuf {
            let path = self.path().join(name);
            if let Some(parent) = path.parent() {
                std::fs::create_dir_all(parent).unwrap();
            }
            std::fs::write(&path, text).unwrap();
            path
        }
    }

    const CUBE: &str = "v 0 0 0\nv 0 0 1\nv 1 0 0\nv 1 0 1\nv 1 1 0\nv 1 1 1\nv 0 1 0\nv 0 1 1\n\
        f 1 3 2\nf 3 4 2\nf 3 5 4\nf 5 6 4\nf 5 7 6\nf 7 8 6\nf 7 1 8\nf 1 2 8\n\
        f 1 5 3\nf 1 7 5\nf 2 4 6\nf 2 6 8\n";

    fn resources() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../resources")
    }

    #[test]
    fn cube_has_eight_positions_and_twelve_triangles() {
        let dir = TempDir::new("cube");
        let model = load_model(&dir.write("cube.obj", CUBE)).unwrap();
        assert_eq!(model.meshes.len(), 1);
        let mesh = &model.meshes[0];
        assert_eq!(mesh.positions.len(), 8);
        assert_eq!(mesh.triangle_count(), 12);
        assert!(mesh.normals.is_empty(), "assimp must not invent normals");
        assert!(mesh.uvs.is_empty());
        assert!(mesh.tangents.is_empty());
        // Triangles keep their file winding: the first one lies in y = 0 with an outward normal.
        let t: Vec<Vec3> = mesh.indices[..3]
            .iter()
            .map(|&i| mesh.positions[i as usize])
            .collect();
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        assert!(n.y < 0.0 && t.iter().all(|p| p.y == 0.0), "{t:?}");
        assert!(model.path.is_absolute());
        assert!(model.warnings.is_empty(), "{:?}", model.warnings);
        assert_eq!(model.materials.len(), 1);
    }

    #[test]
    fn quad_with_uvs_and_normals_is_triangulated() {
        let dir = TempDir::new("quad");
        let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
            vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n\
            f 1/1/1 2/2/1 3/3/1 4/4/1\n";
        let model = load_model(&dir.write("quad.obj", obj)).unwrap();
        let mesh = &model.meshes[0];
        assert_eq!(mesh.triangle_count(), 2);
        assert_eq!(mesh.positions.len(), 4);
        assert_eq!(mesh.normals, vec![Vec3::Z; 4]);
        for (p, uv) in mesh.positions.iter().zip(&mesh.uvs) {
            // Not flipped: uv equals the xy position here.
            assert_eq!(*uv, p.truncate());
        }
        assert_eq!(mesh.tangents.len(), 4);
        assert!(
            mesh.tangents[0].abs_diff_eq(Vec3::X, 1e-5),
            "{:?}",
            mesh.tangents[0]
        );
        assert_eq!(mesh.bitangents.len(), 4);
    }

    #[test]
    fn material_values_and_texture_paths() {
        let dir = TempDir::new("mtl");
        dir.write("textures/_Diffuse.png", "png");
        dir.write("textures/_Normal.png", "png");
        dir.write("textures/_Height.png", "png");
        dir.write("textures/_Ao.png", "png");
        dir.write("textures/_Glossiness.png", "png");
        dir.write("spec.png", "png");
        let mtl = "newmtl Body\nNs 10.000002\nKa 0.1 0.1 0.1\nKd 0.5882 0.4039 0.1451\n\
            Ks 0.2 0.2 0.2\nKe 0 0 0\nNi 1.5\nd 1\nillum 1\n\
            map_Kd textures\\\\_Diffuse.png\nnorm textures\\_Normal.png\n\
            map_bump textures/_Height.png\nmap_Ka .\\textures\\_Ao.png\n\
            map_Ns textures\\\\_Glossiness.png\nmap_Ks spec.png\nmap_d missing.png\n";
        dir.write("m.mtl", mtl);
        let obj = format!("mtllib m.mtl\nusemtl Body\n{CUBE}");
        let model = load_model(&dir.write("m.obj", &obj)).unwrap();
        let body = &model.materials[model.meshes[0].material_index];
        assert_eq!(body.name, "Body");
        assert!((body.shininess - 10.000002).abs() < 1e-4);
        assert_eq!(body.ambient, Vec3::splat(0.1));
        assert_eq!(body.diffuse, Vec3::new(0.5882, 0.4039, 0.1451));
        assert_eq!(body.specular, Vec3::splat(0.2));
        assert_eq!(body.emissive, Vec3::ZERO);
        let tex = dir.path().join("textures");
        assert_eq!(
            body.texture(TextureKind::Diffuse),
            Some(tex.join("_Diffuse.png").as_path())
        );
        assert_eq!(
            body.texture(TextureKind::Normals),
            Some(tex.join("_Normal.png").as_path())
        );
        assert_eq!(
            body.texture(TextureKind::Height),
            Some(tex.join("_Height.png").as_path())
        );
        assert_eq!(
            body.texture(TextureKind::Ambient),
            Some(tex.join("_Ao.png").as_path())
        );
        assert_eq!(
            body.texture(TextureKind::Shininess),
            Some(tex.join("_Glossiness.png").as_path())
        );
        assert_eq!(
            body.texture(TextureKind::Specular),
            Some(dir.path().join("spec.png").as_path())
        );
        assert_eq!(body.texture(TextureKind::Opacity), None);
        assert_eq!(model.warnings.len(), 1, "{:?}", model.warnings);
        assert!(model.warnings[0].contains("missing.png"));
    }

    #[test]
    fn texture_paths_are_normalised() {
        let dir = Path::new("/models/glava");
        let expected = dir.join("textures").join("_Diffuse.png");
        assert_eq!(
            resolve_texture_path(dir, "textures\\\\_Diffuse.png"),
            expected
        );
        assert_eq!(
            resolve_texture_path(dir, "textures\\_Diffuse.png"),
            expected
        );
        assert_eq!(resolve_texture_path(dir, "textures/_Diffuse.png"), expected);
        assert_eq!(
            resolve_texture_path(dir, " textures//_Diffuse.png\r"),
            expected
        );
        assert_eq!(resolve_texture_path(dir, ".\\tex.jpg"), dir.join("tex.jpg"));
        assert_eq!(resolve_texture_path(dir, "./tex.jpg"), dir.join("tex.jpg"));
        assert_eq!(
            resolve_texture_path(dir, "../shared/tex.jpg"),
            dir.join("..").join("shared").join("tex.jpg")
        );
        assert_eq!(
            resolve_texture_path(dir, "/abs/tex.jpg"),
            PathBuf::from("/abs/tex.jpg")
        );
    }

    #[test]
    fn missing_texture_is_a_warning() {
        let dir = TempDir::new("notex");
        dir.write("m.mtl", "newmtl A\nKd 1 0 0\nmap_Kd textures\\\\nope.png\n");
        let obj = format!("mtllib m.mtl\nusemtl A\n{CUBE}");
        let model = load_model(&dir.write("m.obj", &obj)).unwrap();
        let mat = &model.materials[model.meshes[0].material_index];
        assert_eq!(mat.diffuse, Vec3::X);
        assert!(mat.textures.is_empty());
        assert_eq!(model.warnings.len(), 1);
        let expected = dir.path().join("textures").join("nope.png");
        assert!(
            model.warnings[0].contains(&expected.display().to_string()),
            "{}",
            model.warnings[0]
        );
    }

    #[test]
    fn missing_file_names_the_absolute_path() {
        let err = load_model(Path::new("no/such/model.obj")).unwrap_err();
        match &err {
            ImportError::NotFound { path } => {
                assert!(path.is_absolute());
                assert!(path.ends_with("no/such/model.obj"));
            }
            other => panic!("{other:?}"),
        }
        assert!(err.to_string().contains("model.obj"));
    }

    #[test]
    fn folder_is_unreadable() {
        let dir = TempDir::new("folder");
        let err = load_model(dir.path()).unwrap_err();
        assert!(matches!(err, ImportError::Unreadable { .. }), "{err:?}");
    }

    #[test]
    fn malformed_files_are_errors() {
        let dir = TempDir::new("bad");
        let empty = load_model(&dir.write("empty.obj", "")).unwrap_err();
        assert!(matches!(empty, ImportError::Empty { .. }), "{empty:?}");

        let garbage = load_model(&dir.write("garbage.obj", "hello\x01 world\nthis is no model\n"))
            .unwrap_err();
        // Assimp's OBJ reader skips lines it does not know, so text is "a model without faces".
        assert!(
            matches!(garbage, ImportError::NoTriangles { .. }),
            "{garbage:?}"
        );
        let unknown = load_model(&dir.write("x.notaformat", "hello world\n")).unwrap_err();
        assert!(
            matches!(unknown, ImportError::NotAModel { .. }),
            "{unknown:?}"
        );
        let lines = load_model(&dir.write("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n")).unwrap_err();
        assert!(
            matches!(lines, ImportError::NoTriangles { .. }),
            "{lines:?}"
        );
        let points =
            load_model(&dir.write("points.obj", "v 0 0 0\nv 1 0 0\np 1\np 2\n")).unwrap_err();
        assert!(
            matches!(points, ImportError::NoTriangles { .. }),
            "{points:?}"
        );
        let nan = load_model(&dir.write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"))
            .unwrap_err();
        assert!(matches!(nan, ImportError::NonFinite { .. }), "{nan:?}");
        let inf = load_model(&dir.write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n"))
            .unwrap_err();
        assert!(matches!(inf, ImportError::NonFinite { .. }), "{inf:?}");
    }

    #[test]
    fn lines_beside_triangles_are_skipped_with_a_warning() {
        let dir = TempDir::new("mixed");
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\nl 3 4\n";
        let model = load_model(&dir.write("mixed.obj", obj)).unwrap();
        assert_eq!(model.meshes.len(), 1);
        assert_eq!(model.meshes[0].triangle_count(), 1);
        assert_eq!(model.warnings.len(), 1, "{:?}", model.warnings);
        assert!(model.warnings[0].contains("points or lines"));
    }

    #[test]
    fn index_range_limit() {
        assert!(fits_u32_indices(0));
        assert!(fits_u32_indices(u32::MAX as usize));
        assert!(!fits_u32_indices(u32::MAX as usize + 1));
    }

    #[test]
    fn default_material_is_grey() {
        let m = MaterialData::default();
        assert_eq!(m.diffuse.x, m.diffuse.y);
        assert_eq!(m.diffuse.y, m.diffuse.z);
        assert!(m.diffuse.x > 0.0 && m.shininess > 0.0);
        assert_eq!(m.texture(TextureKind::Diffuse), None);
    }

    #[test]
    fn generated_cube_resource() {
        let model = load_model(&resources().join("kocka.obj")).unwrap();
        assert_eq!(model.meshes.len(), 1);
        assert_eq!(model.meshes[0].positions.len(), 8);
        assert_eq!(model.meshes[0].triangle_count(), 12);
    }

    #[test]
    fn generated_robot_head_resource() {
        let model = load_model(&resources().join("glava/glava.obj")).unwrap();
        assert!(model.warnings.is_empty(), "{:?}", model.warnings);
        let mesh = &model.meshes[0];
        assert_eq!(mesh.normals.len(), mesh.positions.len());
        assert_eq!(mesh.uvs.len(), mesh.positions.len());
        let mat = &model.materials[mesh.material_index];
        assert_eq!(mat.name, "Body");
        let diffuse = mat.texture(TextureKind::Diffuse).unwrap();
        assert!(diffuse.is_file() && diffuse.ends_with("textures/_Diffuse.png"));
        for kind in [
            TextureKind::Normals,
            TextureKind::Height,
            TextureKind::Ambient,
            TextureKind::Shininess,
        ] {
            assert!(mat.texture(kind).is_some_and(Path::is_file), "{kind:?}");
        }
    }

    #[test]
    fn generated_scene_resources() {
        for name in ["floor", "sphere", "torus", "cube_uv", "frame"] {
            let path = resources().join("scene").join(format!("{name}.obj"));
            let model = load_model(&path).unwrap();
            assert!(model.warnings.is_empty(), "{name}: {:?}", model.warnings);
            let mesh = &model.meshes[0];
            assert_eq!(mesh.normals.len(), mesh.positions.len(), "{name}");
            assert_eq!(mesh.uvs.len(), mesh.positions.len(), "{name}");
            let mat = &model.materials[mesh.material_index];
            assert!(mat.texture(TextureKind::Diffuse).is_some(), "{name}");
            if name == "cube_uv" {
                assert_eq!((mesh.positions.len(), mesh.triangle_count()), (24, 12));
            }
        }
    }

    #[test]
    fn foreign_absolute_paths_fall_back_to_the_model_folder() {
        let dir = TempDir::new("foreign");
        std::fs::create_dir_all(dir.path().join("textures")).unwrap();
        std::fs::write(dir.path().join("textures/skin.png"), b"x").unwrap();
        std::fs::write(dir.path().join("eye.png"), b"x").unwrap();
        let r = resolve_texture_path(dir.path(), r"C:\Users\author\maps\skin.png");
        assert_eq!(r, dir.path().join("textures/skin.png"));
        let r = resolve_texture_path(dir.path(), "/home/author/eye.png");
        assert_eq!(r, dir.path().join("eye.png"));
        // Nothing anywhere: the path as written, so the warning names it.
        let r = resolve_texture_path(dir.path(), "maps/none.png");
        assert_eq!(r, dir.path().join("maps/none.png"));
    }
}
