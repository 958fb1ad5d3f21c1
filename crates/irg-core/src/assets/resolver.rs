//! Where `shaders/` and `resources/` are found, so no run depends on the working directory.
use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// Environment variable that points at a folder holding `shaders/` and `resources/`.
pub const ASSETS_ENV: &str = "IRG_ASSETS";

/// A shader or resource could not be found; lists every place that was tried.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    /// No asset root holds a `shaders/` folder.
    #[error("cannot find the asset folders (shaders/, resources/). Tried:\n{}\nSet {ASSETS_ENV} to the folder that holds them, or run `cargo xtask dist`.", list(.tried))]
    NoRoot {
        /// Candidate roots, in the order tried.
        tried: Vec<PathBuf>,
    },
    /// The root was found but the file is not in it.
    #[error("{kind} `{name}` not found. Tried:\n{}", list(.tried))]
    NotFound {
        /// "shader" or "resource".
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// Every path that was looked at.
        tried: Vec<PathBuf>,
    },
}

fn list(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| format!("  {}", p.display()))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Finds `shaders/` and `resources/` without ever depending on the working directory alone.
///
/// The order: `IRG_ASSETS`; the folder beside the executable (what `cargo xtask dist`
/// lays out: the template's post-build copy); the workspace root known at compile time. Running from
/// the workspace therefore always sees the edited shaders, never a stale copy.
#[derive(Debug, Clone)]
pub struct Assets {
    roots: Vec<PathBuf>,
}

impl Assets {
    /// Locates the asset roots for this process.
    pub fn locate() -> Result<Self, AssetError> {
        let exe_dir = std::env::current_exe()
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf));
        Self::locate_from(
            std::env::var_os(ASSETS_ENV),
            exe_dir.as_deref(),
            &workspace_root(),
        )
    }

    /// The lookup with its inputs made explicit (for tests and tools). Every candidate that holds a
    /// `shaders/` or `resources/` folder is kept, in order, so a dist folder without one of them
    /// still finds the other in the workspace.
    pub fn locate_from(
        env: Option<OsString>,
        exe_dir: Option<&Path>,
        workspace: &Path,
    ) -> Result<Self, AssetError> {
        let mut candidates = Vec::new();
        if let Some(env) = env.filter(|e| !e.is_empty()) {
            candidates.push(PathBuf::from(env));
        }
        if let Some(dir) = exe_dir {
            candidates.push(dir.to_path_buf());
        }
        candidates.push(workspace.to_path_buf());
        let roots: Vec<PathBuf> = candidates
            .iter()
            .filter(|c| c.join("shaders").is_dir() || c.join("resources").is_dir())
            .cloned()
            .collect();
        if roots.is_empty() {
            return Err(AssetError::NoRoot {
                tried: candidates.iter().map(|c| c.join("shaders")).collect(),
            });
        }
        Ok(Assets { roots })
    }

    /// An explicit single root (tests, `dist` checks).
    pub fn with_root(root: impl Into<PathBuf>) -> Self {
        Assets {
            roots: vec![root.into()],
        }
    }

    /// The first root found (the one with the highest priority).
    pub fn root(&self) -> &Path {
        &self.roots[0]
    }

    /// The `resources/` folder in use: that of the first root that has one.
    pub fn resource_dir(&self) -> Option<PathBuf> {
        self.roots
            .iter()
            .map(|r| r.join("resources"))
            .find(|d| d.is_dir())
    }

    /// Path of a shader file, e.g. `shader("vjezba3/triangles.vert")`.
    pub fn shader(&self, name: &str) -> Result<PathBuf, AssetError> {
        self.find("shaders", "shader", name)
    }

    /// Path of a resource file, e.g. `resource("glava/glava.obj")`.
    pub fn resource(&self, name: &str) -> Result<PathBuf, AssetError> {
        self.find("resources", "resource", name)
    }

    /// Every `shaders/` folder in use, for the hot-reload watcher.
    pub fn shader_dirs(&self) -> Vec<PathBuf> {
        self.roots
            .iter()
            .map(|r| r.join("shaders"))
            .filter(|d| d.is_dir())
            .collect()
    }

    fn find(&self, folder: &str, kind: &'static str, name: &str) -> Result<PathBuf, AssetError> {
        let tried: Vec<PathBuf> = self
            .roots
            .iter()
            .map(|r| r.join(folder).join(name))
            .collect();
        match tried.iter().find(|p| p.is_file()) {
            Some(p) => Ok(p.clone()),
            None => Err(AssetError::NotFound {
                kind,
                name: name.to_string(),
                tried,
            }),
        }
    }
}

/// Whether two paths name the same file: equal as written, or equal once both are made canonical
/// (a path spelled with `..` or a leading `./`, as file watchers may report it, or a symlink).
/// Paths that do not exist compare as written.
pub fn same_file(a: &Path, b: &Path) -> bool {
    a == b || matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// The workspace root as seen when irg-core was compiled: `crates/irg-core/../..`, with the `..`
/// resolved so that paths printed from it read naturally.
pub fn workspace_root() -> PathBuf {
    let mut root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    root.pop();
    root.pop();
    root
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh temporary folder (removed when the returned value is dropped, also on panic)
    /// holding the folders `with`.
    fn temp_root(name: &str, with: &[&str]) -> tempfile::TempDir {
        let dir = tempfile::Builder::new()
            .prefix(&format!("irg-assets-{name}-"))
            .tempdir()
            .unwrap();
        for w in with {
            std::fs::create_dir_all(dir.path().join(w)).unwrap();
        }
        dir
    }

    #[test]
    fn environment_variable_comes_first() {
        let env_dir = temp_root("env", &["shaders"]);
        let env = env_dir.path();
        std::fs::write(env.join("shaders/a.vert"), "x").unwrap();
        let exe_dir = temp_root("env-exe", &["shaders"]);
        let exe = exe_dir.path();
        std::fs::write(exe.join("shaders/a.vert"), "y").unwrap();
        let a = Assets::locate_from(
            Some(env.as_os_str().to_owned()),
            Some(exe),
            &workspace_root(),
        )
        .unwrap();
        assert_eq!(a.shader("a.vert").unwrap(), env.join("shaders/a.vert"));
    }

    #[test]
    fn folder_beside_the_executable_comes_before_the_workspace() {
        let exe_dir = temp_root("exe", &["shaders", "resources"]);
        let exe = exe_dir.path();
        std::fs::write(exe.join("resources/k.obj"), "v 0 0 0").unwrap();
        let a = Assets::locate_from(None, Some(exe), &workspace_root()).unwrap();
        assert_eq!(a.root(), exe);
        assert_eq!(a.resource("k.obj").unwrap(), exe.join("resources/k.obj"));
    }

    #[test]
    fn workspace_root_is_the_fallback() {
        let empty = temp_root("empty", &[]);
        let a = Assets::locate_from(None, Some(empty.path()), &workspace_root()).unwrap();
        assert_eq!(a.root(), workspace_root().as_path());
        assert!(a.shader_dirs().iter().all(|d| d.ends_with("shaders")));
    }

    #[test]
    fn empty_environment_variable_is_ignored() {
        let a = Assets::locate_from(Some(OsString::new()), None, &workspace_root()).unwrap();
        assert_eq!(a.root(), workspace_root().as_path());
    }

    #[test]
    fn nothing_found_lists_every_place_tried() {
        let (env, exe, ws) = (
            temp_root("none-env", &[]),
            temp_root("none-exe", &[]),
            temp_root("none-ws", &[]),
        );
        let err = Assets::locate_from(
            Some(env.path().as_os_str().to_owned()),
            Some(exe.path()),
            ws.path(),
        )
        .unwrap_err();
        let text = err.to_string();
        for p in [&env, &exe, &ws] {
            assert!(
                text.contains(&p.path().join("shaders").display().to_string()),
                "{text}"
            );
        }
        assert!(text.contains(ASSETS_ENV));
    }

    #[test]
    fn missing_file_lists_paths() {
        let exe_dir = temp_root("miss", &["shaders"]);
        let exe = exe_dir.path();
        let a = Assets::locate_from(None, Some(exe), &workspace_root()).unwrap();
        let err = a.shader("nope/x.frag").unwrap_err().to_string();
        assert!(
            err.contains(&exe.join("shaders/nope/x.frag").display().to_string()),
            "{err}"
        );
        assert!(err.contains("shader `nope/x.frag` not found"), "{err}");
    }
}
