//! `resources/kocka.obj`: the cube listing of lab 4, chapter 4.1.

/// The manual's vertices in its order; the PDF text lost the first line, `v 0.0 0.0 0.0`.
const VERTICES: [[f32; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 0.0, 0.0],
    [1.0, 0.0, 1.0],
    [1.0, 1.0, 0.0],
    [1.0, 1.0, 1.0],
    [0.0, 1.0, 0.0],
    [0.0, 1.0, 1.0],
];

/// The manual's triangles (1-based, as in the file), counter-clockwise seen from outside.
const FACES: [[u32; 3]; 12] = [
    [1, 3, 2],
    [3, 4, 2],
    [3, 5, 4],
    [5, 6, 4],
    [5, 7, 6],
    [7, 8, 6],
    [7, 1, 8],
    [1, 2, 8],
    [1, 5, 3],
    [1, 7, 5],
    [2, 4, 6],
    [2, 6, 8],
];

/// The file text, in the manual's format (`v x y z` with one decimal, `f a b c`).
pub fn text() -> String {
    let mut out = String::new();
    for [x, y, z] in VERTICES {
        out.push_str(&format!("v {x:.1} {y:.1} {z:.1}\n"));
    }
    for [a, b, c] in FACES {
        out.push_str(&format!("f {a} {b} {c}\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn every_triangle_faces_away_from_the_centre() {
        let v = |i: u32| Vec3::from_array(VERTICES[i as usize - 1]);
        let centre = Vec3::splat(0.5);
        for f in FACES {
            // Formula 4.2 of the manual.
            let n = (v(f[1]) - v(f[0])).cross(v(f[2]) - v(f[0]));
            assert!(n.dot(v(f[0]) - centre) > 0.0, "{f:?}");
        }
    }

    #[test]
    fn text_starts_with_the_lost_line() {
        let t = text();
        assert!(t.starts_with("v 0.0 0.0 0.0\nv 0.0 0.0 1.0\n"));
        assert_eq!(t.lines().count(), 20);
        assert!(t.ends_with("f 2 6 8\n"));
    }
}
