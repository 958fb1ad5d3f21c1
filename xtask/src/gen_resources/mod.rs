//! `cargo xtask gen-resources`: deterministic generation of everything under `resources/`.
//!
//! Running it twice gives byte-identical files (fixed integer hashes instead of an RNG, fixed
//! float formatting, PNG encoding without time stamps), so the generated files can be committed
//! and a rerun shows no diff.
//!
//! MTL keyword -> texture kind, as assimp 5.2 reports them (checked by irg-core's import tests):
//! `map_Kd` -> Diffuse, `map_Ka` -> Ambient (the robot's ambient occlusion map), `norm` -> Normals,
//! `map_Ns` -> Shininess (glossiness), `map_bump` -> Height.

mod glava;
mod kocka;
mod obj;
mod scene;
mod texture;

use std::path::Path;

/// Writes `kocka.obj`, `glava/` and `scene/` into `root/resources/`.
pub fn run(root: &Path) -> anyhow::Result<()> {
    let resources = root.join("resources");
    texture::write(&resources.join("kocka.obj"), kocka::text().as_bytes())?;
    glava::write_all(&resources.join("glava"))?;
    scene::write_all(&resources.join("scene"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;
    use std::path::PathBuf;

    fn files(dir: &std::path::Path) -> BTreeMap<PathBuf, Vec<u8>> {
        let mut out = BTreeMap::new();
        let mut stack = vec![dir.to_path_buf()];
        while let Some(d) = stack.pop() {
            for entry in std::fs::read_dir(&d).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    stack.push(path);
                } else {
                    let rel = path.strip_prefix(dir).unwrap().to_path_buf();
                    out.insert(rel, std::fs::read(&path).unwrap());
                }
            }
        }
        out
    }

    #[test]
    fn generation_is_deterministic_and_small() {
        let base = tempfile::tempdir().unwrap();
        let (a, b) = (base.path().join("a"), base.path().join("b"));
        super::run(&a).unwrap();
        super::run(&b).unwrap();
        let (fa, fb) = (files(&a), files(&b));
        drop(base);
        assert!(fa.len() >= 20, "{:?}", fa.keys().collect::<Vec<_>>());
        assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
        for (path, bytes) in &fa {
            assert!(
                fb[path] == *bytes,
                "{} differs between runs",
                path.display()
            );
        }
        let total: usize = fa.values().map(Vec::len).sum();
        assert!(total < 8 * 1024 * 1024, "resources/ would be {total} bytes");
    }
}
