//! Where anything in the scene is: position, orientation, scale, and the matrices they give.
use glam::{Mat3, Mat4, Quat, Vec3};

/// Position, orientation and scale of anything placed in the scene (an object, the camera, a
/// light). Local axes follow OpenGL's camera convention: +x right, +y up, -z forward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Position in world space.
    pub position: Vec3,
    /// Orientation: rotates local axes into world axes.
    pub orientation: Quat,
    /// Scale along the local axes.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            position: Vec3::ZERO,
            orientation: Quat::IDENTITY,
            scale: Vec3::ONE,
        }
    }
}

impl Transform {
    /// The identity transform at `position`.
    pub fn at(position: Vec3) -> Self {
        Transform {
            position,
            ..Default::default()
        }
    }

    /// Places it at `position`.
    pub fn set_position(&mut self, position: Vec3) {
        self.position = position;
    }

    /// Sets the orientation.
    pub fn set_orientation(&mut self, orientation: Quat) {
        self.orientation = orientation.normalize();
    }

    /// Sets the scale.
    pub fn set_scale(&mut self, scale: Vec3) {
        self.scale = scale;
    }

    /// Moves by `delta` in world coordinates.
    pub fn move_by(&mut self, delta: Vec3) {
        self.position += delta;
    }

    /// Moves by `delta` given in local coordinates (x right, y up, z backwards).
    pub fn move_local(&mut self, delta: Vec3) {
        self.position += self.orientation * delta;
    }

    /// Rotates about a world axis through the object's position.
    pub fn rotate(&mut self, world_axis: Vec3, angle: f32) {
        if let Some(axis) = world_axis.try_normalize() {
            self.orientation = (Quat::from_axis_angle(axis, angle) * self.orientation).normalize();
        }
    }

    /// Rotates about one of its own axes.
    pub fn rotate_local(&mut self, local_axis: Vec3, angle: f32) {
        if let Some(axis) = local_axis.try_normalize() {
            self.orientation = (self.orientation * Quat::from_axis_angle(axis, angle)).normalize();
        }
    }

    /// Multiplies the scale.
    pub fn scale_by(&mut self, factor: Vec3) {
        self.scale *= factor;
    }

    /// Local +x in world space.
    pub fn right(&self) -> Vec3 {
        self.orientation * Vec3::X
    }

    /// Local +y in world space.
    pub fn up(&self) -> Vec3 {
        self.orientation * Vec3::Y
    }

    /// Local -z in world space: where a camera looks.
    pub fn forward(&self) -> Vec3 {
        self.orientation * Vec3::NEG_Z
    }

    /// Turns it so that -z points at `target`, with `up` projected onto the image plane as +y
    /// (book 6.4). Nothing changes when `target` is the position itself. When `up` is parallel to
    /// the viewing direction (or zero) it names no image-plane direction, and the world axis least
    /// parallel to the viewing direction is used instead, so looking straight down with up = +y
    /// still gives a finite orientation.
    pub fn look_at(&mut self, target: Vec3, up: Vec3) {
        let dir = target - self.position;
        let len2 = dir.length_squared();
        if len2.is_nan() || len2 <= 0.0 {
            return;
        }
        let Some(forward) = dir.try_normalize() else {
            // A direction too long for f32 names none either: look along -z, as the book's
            // lookAt does when eye and centre coincide.
            self.orientation = Quat::IDENTITY;
            return;
        };
        // The test is relative to |up| so a short but valid up vector still counts; a NaN up
        // fails the comparison and takes the fallback too.
        let up = if forward.cross(up).length() > 1e-6 * up.length() {
            up
        } else {
            crate::math::least_parallel_axis(forward)
        };
        let view = Mat4::look_at_rh(self.position, target, up);
        // The view matrix's rotation is the inverse (transpose) of the orientation.
        self.orientation = Quat::from_mat3(&Mat3::from_mat4(view).transpose()).normalize();
    }

    /// M = T * R * S: scale, then rotate, then move (column vectors, V' = M * V).
    pub fn model_matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.orientation, self.position)
    }

    /// The view matrix of an eye with this position and orientation: the inverse of its rigid
    /// motion, R^T * T(-p). Scale is ignored (a camera has none).
    pub fn view_matrix(&self) -> Mat4 {
        let r = Mat4::from_quat(self.orientation.conjugate());
        r * Mat4::from_translation(-self.position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f32::consts::FRAC_PI_2;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-5
    }

    #[test]
    fn model_matrix_scales_rotates_then_translates() {
        let mut t = Transform::at(Vec3::new(1.0, 2.0, 3.0));
        t.rotate(Vec3::Y, FRAC_PI_2);
        t.set_scale(Vec3::splat(2.0));
        // (1,0,0) -> scale (2,0,0) -> rotate about y by 90° -> (0,0,-2) -> translate.
        let p = t.model_matrix().transform_point3(Vec3::X);
        assert!(close(p, Vec3::new(1.0, 2.0, 1.0)), "{p}");
    }

    #[test]
    fn view_matrix_is_the_inverse_of_the_rigid_motion() {
        let mut t = Transform::at(Vec3::new(3.0, 4.0, 1.0));
        t.look_at(Vec3::ZERO, Vec3::Y);
        let v = t.view_matrix();
        assert!(close(v.transform_point3(t.position), Vec3::ZERO));
        // The target is straight ahead on -z.
        let target = v.transform_point3(Vec3::ZERO);
        assert!(
            target.x.abs() < 1e-5 && target.y.abs() < 1e-5 && target.z < 0.0,
            "{target}"
        );
        // Same as glam's (and the book's) lookAt.
        let book = Mat4::look_at_rh(t.position, Vec3::ZERO, Vec3::Y);
        assert!(v.abs_diff_eq(book, 1e-5), "{v} vs {book}");
    }

    #[test]
    fn looking_along_up_or_at_itself_stays_finite() {
        let mut t = Transform::at(Vec3::new(0.0, 5.0, 0.0));
        t.look_at(Vec3::ZERO, Vec3::Y);
        assert!(t.orientation.is_finite());
        assert!(close(t.forward(), Vec3::NEG_Y), "{}", t.forward());
        let before = t.orientation;
        t.look_at(t.position, Vec3::Y);
        assert_eq!(t.orientation, before, "no direction: nothing changes");
    }

    #[test]
    fn local_moves_follow_the_orientation() {
        let mut t = Transform::default();
        t.rotate(Vec3::Y, FRAC_PI_2);
        assert!(close(t.forward(), Vec3::NEG_X));
        t.move_local(Vec3::new(0.0, 0.0, -1.0));
        assert!(close(t.position, Vec3::NEG_X));
        t.rotate_local(Vec3::X, FRAC_PI_2);
        assert!(close(t.up(), Vec3::X), "{}", t.up());
        t.move_by(Vec3::Y);
        assert!(close(t.position, Vec3::new(-1.0, 1.0, 0.0)));
    }
}
