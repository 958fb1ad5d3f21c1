//! The data model of lab 3: the clicked vertices and the triangles that lean on each other.

use irg_core::glam::{Vec2, Vec3};

/// One entry per click (position and the colour current at that moment) and the index list of the
/// triangles: no vertex or colour is stored twice, triangles only refer to vertices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Drawing {
    positions: Vec<Vec2>,
    colors: Vec<Vec3>,
    indices: Vec<u32>,
}

impl Drawing {
    /// Adds a clicked vertex. From the third click on, it closes a triangle with the two vertices
    /// before it (so 5 clicks give 3 triangles).
    pub fn add(&mut self, position: Vec2, color: Vec3) {
        self.positions.push(position);
        self.colors.push(color);
        // BEGIN SOLUTION
        // task: the index list: from the third click on, each click closes a triangle with the two vertices before it, no vertex stored twice (lab 3, 3.2)
        let n = self.positions.len() as u32;
        if n >= 3 {
            self.indices.extend_from_slice(&[n - 3, n - 2, n - 1]);
        }
        // END SOLUTION
    }

    /// Removes the last vertex and the triangle it closed; `false` when there was none.
    pub fn undo(&mut self) -> bool {
        if self.positions.pop().is_none() {
            return false;
        }
        self.colors.pop();
        self.indices.truncate(3 * self.triangle_count());
        true
    }

    /// Forgets every vertex.
    pub fn clear(&mut self) {
        *self = Drawing::default();
    }

    /// Vertex positions in NDC, in click order.
    pub fn positions(&self) -> &[Vec2] {
        &self.positions
    }

    /// Vertex colours, parallel to [`Drawing::positions`].
    pub fn colors(&self) -> &[Vec3] {
        &self.colors
    }

    /// Indices for `glDrawElements(GL_TRIANGLES)`: three per triangle.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether nothing was clicked yet.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Number of triangles: every vertex after the second closes one.
    pub fn triangle_count(&self) -> usize {
        self.positions.len().saturating_sub(2)
    }

    /// Indices for `glDrawElements(GL_TRIANGLE_STRIP)`. A strip makes triangle i of vertices
    /// i, i+1, i+2, which is exactly how the clicks build triangles, so the strip's index list is
    /// simply every vertex in click order (the strip flips every second triangle's winding, which
    /// does not matter without face culling).
    pub fn strip_indices(&self) -> impl Iterator<Item = u32> {
        // BEGIN SOLUTION
        // task: extra (0.3 points): the index list for glDrawElements with GL_TRIANGLE_STRIP (lab 3, extra tasks)
        // starter: missing!();
        // starter: 0..0
        0..self.positions.len() as u32
        // END SOLUTION
    }

    /// The centroid of triangle `i` (where its interior colour is the mean of its vertices').
    pub fn centroid(&self, i: usize) -> Option<Vec2> {
        let t = self.indices.get(3 * i..3 * i + 3)?;
        Some(t.iter().map(|&v| self.positions[v as usize]).sum::<Vec2>() / 3.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn clicks(n: usize) -> Drawing {
        let mut d = Drawing::default();
        for i in 0..n {
            d.add(
                Vec2::new(i as f32 * 0.1, (i % 2) as f32 * 0.5),
                Vec3::splat(i as f32 / 10.0),
            );
        }
        d
    }

    #[test]
    fn every_click_after_the_second_closes_a_triangle() {
        for (n, triangles) in [(0, 0), (1, 0), (2, 0), (3, 1), (5, 3), (10, 8)] {
            let d = clicks(n);
            assert_eq!((d.len(), d.triangle_count()), (n, triangles));
            assert_eq!(d.indices().len(), 3 * triangles);
            assert_eq!(d.colors().len(), n);
        }
        assert_eq!(clicks(5).indices(), &[0, 1, 2, 1, 2, 3, 2, 3, 4]);
    }

    #[test]
    fn strip_indices_give_the_same_triangles() {
        let d = clicks(6);
        let strip: Vec<u32> = d.strip_indices().collect();
        let from_strip: Vec<u32> = strip.windows(3).flatten().copied().collect();
        assert_eq!(from_strip, d.indices());
    }

    #[test]
    fn undo_removes_the_last_vertex_and_its_triangle() {
        let mut d = clicks(5);
        assert!(d.undo());
        assert_eq!(d, clicks(4));
        for _ in 0..4 {
            assert!(d.undo());
        }
        assert!(!d.undo());
        assert!(d.is_empty());
        let mut d = clicks(3);
        d.clear();
        assert_eq!(d, Drawing::default());
    }

    #[test]
    fn centroid_is_the_mean_of_the_triangle() {
        let d = clicks(4);
        let c = d.centroid(1).unwrap();
        let expected = (d.positions()[1] + d.positions()[2] + d.positions()[3]) / 3.0;
        assert!((c - expected).length() < 1e-6);
        assert_eq!(d.centroid(2), None);
    }
}
