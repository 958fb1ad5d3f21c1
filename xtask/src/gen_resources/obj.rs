//! Writing OBJ and MTL text from generated geometry.

use std::fmt::Write as _;

use glam::{Vec2, Vec3};

/// Geometry in the `v/vt/vn` form of the course's files: vertex `i` has position, uv and normal
/// `i`, so a face corner is written `i/i/i`.
#[derive(Default)]
pub struct ObjBuilder {
    /// `v` lines.
    pub positions: Vec<Vec3>,
    /// `vt` lines, OBJ convention (v up).
    pub uvs: Vec<Vec2>,
    /// `vn` lines, unit length.
    pub normals: Vec<Vec3>,
    /// Polygons (triangles or quads) as 0-based vertex indices, counter-clockwise from outside.
    pub faces: Vec<Vec<u32>>,
}

impl ObjBuilder {
    /// Adds one vertex and returns its 0-based index.
    pub fn vertex(&mut self, position: Vec3, uv: Vec2, normal: Vec3) -> u32 {
        let index = self.positions.len() as u32;
        self.positions.push(position);
        self.uvs.push(uv);
        self.normals.push(normal.normalize());
        index
    }

    /// Adds a polygon; corners must be counter-clockwise seen from the side the normals face.
    pub fn face(&mut self, corners: &[u32]) {
        self.faces.push(corners.to_vec());
    }

    /// Adds the quads of a `(cols + 1) x (rows + 1)` vertex grid whose first vertex is `first`,
    /// laid out row by row with columns along the surface's u direction and rows along v.
    pub fn grid(&mut self, first: u32, cols: u32, rows: u32) {
        let stride = cols + 1;
        for r in 0..rows {
            for c in 0..cols {
                let a = first + r * stride + c;
                self.face(&[a, a + 1, a + 1 + stride, a + stride]);
            }
        }
    }

    /// The OBJ text, with `mtllib`/`usemtl` lines naming `material` from `mtl_file`.
    pub fn to_obj(&self, header: &str, mtl_file: &str, material: &str, object: &str) -> String {
        let mut out = String::new();
        for line in header.lines() {
            let _ = writeln!(out, "# {line}");
        }
        let _ = writeln!(
            out,
            "# {} vertices, {} faces",
            self.positions.len(),
            self.faces.len()
        );
        let _ = writeln!(out, "mtllib {mtl_file}");
        let _ = writeln!(out, "o {object}");
        for p in &self.positions {
            let _ = writeln!(out, "v {} {} {}", num(p.x), num(p.y), num(p.z));
        }
        for t in &self.uvs {
            let _ = writeln!(out, "vt {} {}", num(t.x), num(t.y));
        }
        for n in &self.normals {
            let _ = writeln!(out, "vn {} {} {}", num(n.x), num(n.y), num(n.z));
        }
        let _ = writeln!(out, "usemtl {material}");
        let _ = writeln!(out, "s 1");
        for f in &self.faces {
            out.push('f');
            for &i in f {
                let k = i + 1;
                let _ = write!(out, " {k}/{k}/{k}");
            }
            out.push('\n');
        }
        out
    }
}

/// Six decimals like the course's files; `-0.000000` is written as `0.000000` so that output does
/// not depend on the sign of a rounding residue.
fn num(x: f32) -> String {
    let s = format!("{x:.6}");
    if s == "-0.000000" {
        "0.000000".to_owned()
    } else {
        s
    }
}

/// A Phong material in the layout of the course's `glava.mtl`, plus extra `map` lines.
pub struct Mtl<'a> {
    /// `newmtl`.
    pub name: &'a str,
    /// `Ns`, the Phong exponent.
    pub ns: f32,
    /// `Ka`.
    pub ka: Vec3,
    /// `Kd`.
    pub kd: Vec3,
    /// `Ks`.
    pub ks: Vec3,
    /// `(keyword, path)` lines, written verbatim after `illum`.
    pub maps: &'a [(&'a str, &'a str)],
}

impl Mtl<'_> {
    /// The MTL text.
    pub fn to_text(&self) -> String {
        let v = |c: Vec3| format!("{} {} {}", num(c.x), num(c.y), num(c.z));
        let mut out = format!(
            "newmtl {}\nNs {}\nKa {}\nKd {}\nKs {}\nKe 0.000000 0.000000 0.000000\n\
             Ni 1.500000\nd 1.000000\nillum 1\n",
            self.name,
            num(self.ns),
            v(self.ka),
            v(self.kd),
            v(self.ks)
        );
        for (keyword, path) in self.maps {
            let _ = writeln!(out, "{keyword} {path}");
        }
        out
    }
}

#[cfg(test)]
/// Test helpers shared by the generators' tests.
pub mod check {
    use super::ObjBuilder;

    /// Every polygon's normal by formula 4.2 must agree with its vertex normals: that is what
    /// "counter-clockwise seen from outside" means for generated meshes whose normals point out.
    pub fn assert_outward(name: &str, mesh: &ObjBuilder) {
        assert_eq!(mesh.positions.len(), mesh.uvs.len());
        assert_eq!(mesh.positions.len(), mesh.normals.len());
        let mut checked = 0;
        for (fi, f) in mesh.faces.iter().enumerate() {
            assert!(f.len() == 3 || f.len() == 4, "{name}: face {fi}");
            let p = |k: usize| mesh.positions[f[k] as usize];
            // Newell's sum handles slightly non-planar quads.
            let mut n = glam::Vec3::ZERO;
            for k in 0..f.len() {
                n += p(k).cross(p((k + 1) % f.len()));
            }
            if n.length() < 1e-9 {
                continue;
            }
            let avg: glam::Vec3 = f.iter().map(|&i| mesh.normals[i as usize]).sum();
            assert!(
                n.dot(avg) > 0.0,
                "{name}: face {fi} winds clockwise seen from its normals"
            );
            for &i in f {
                let uv = mesh.uvs[i as usize];
                assert!(uv.is_finite(), "{name}: uv of vertex {i}");
            }
            checked += 1;
        }
        assert!(
            checked * 10 >= mesh.faces.len() * 9,
            "{name}: too many degenerate faces"
        );
    }
}
