//! The camera, and the controls of chapter 5.2.3 that steer it or any other transform.
use glam::{Mat4, Vec3};

use super::transform::Transform;
use crate::input::{Control, HeldKeys, Input, Key, MouseButton};

/// A camera: a [`Transform`] (it can be moved like any object) plus the view volume of a
/// perspective projection, given as in the manual by the half-extents of the near plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Where the eye is and where it looks (-z).
    pub transform: Transform,
    /// Half the height of the view volume at the near plane (the manual's ±0.5).
    pub half_height: f32,
    /// Distance of the near plane (the manual's 1).
    pub near: f32,
    /// Distance of the far plane (the manual's 100).
    pub far: f32,
}

impl Default for Camera {
    /// The manual's check of figure 5.2c: eye (3, 4, 1) looking at the origin, up (0, 1, 0), a view
    /// volume of ±0.5 at near 1, far 100.
    fn default() -> Self {
        Camera::looking_at(Vec3::new(3.0, 4.0, 1.0), Vec3::ZERO, Vec3::Y)
    }
}

impl Camera {
    /// A camera at `eye` looking at `centre`, with the manual's view volume.
    pub fn looking_at(eye: Vec3, centre: Vec3, up: Vec3) -> Self {
        let mut transform = Transform::at(eye);
        transform.look_at(centre, up);
        Camera {
            transform,
            half_height: 0.5,
            near: 1.0,
            far: 100.0,
        }
    }

    /// The view matrix (from the transform).
    pub fn view_matrix(&self) -> Mat4 {
        self.transform.view_matrix()
    }

    /// `(l, r, b, t, n, f)` of the view volume for a drawable of this size: the height stays, the
    /// width follows the aspect ratio, so a resized window never stretches the picture.
    pub fn frustum_bounds(&self, width: u32, height: u32) -> [f32; 6] {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let (h, w) = (self.half_height, self.half_height * aspect);
        [-w, w, -h, h, self.near, self.far]
    }

    /// The projection matrix (the manual's `getPerspectiveMatrix`), built by glam: the symmetric
    /// frustum of [`Camera::frustum_bounds`] expressed as a vertical field of view 2·atan(t / n) and
    /// the aspect ratio. Lab 5b builds the same matrix from the bounds with its own `frustum`.
    pub fn perspective_matrix(&self, width: u32, height: u32) -> Mat4 {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let fov_y = 2.0 * (self.half_height / self.near).atan();
        Mat4::perspective_rh_gl(fov_y, aspect, self.near, self.far)
    }
}

/// The camera controls of chapter 5.2.3, usable on any [`Transform`] (the camera or a selected
/// object): mouse up/down turns about the local x axis, left/right about the global y axis; `w`/`s`
/// move along -/+ local z, `a`/`d` along -/+ local x, `e`/`q` along -/+ local y (manual, 5.2.3).
///
/// Speeds are per second and per pixel, so steering does not depend on the frame rate. The mouse
/// steers only while captured (Tab or the middle button toggles capture), so the user can always get
/// the pointer back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FpsControls {
    /// Units per second.
    pub speed: f32,
    /// Radians per pixel of mouse motion.
    pub sensitivity: f32,
    /// Whether mouse motion steers (the cursor is hidden and held).
    pub captured: bool,
}

impl Default for FpsControls {
    fn default() -> Self {
        FpsControls {
            speed: 2.0,
            sensitivity: 0.004,
            captured: false,
        }
    }
}

impl FpsControls {
    /// The controls' lines for an exercise's `CONTROLS`.
    pub const HELP: &'static [Control] = &[
        Control {
            keys: "W/S",
            action: "move forward/back (local -z/+z)",
        },
        Control {
            keys: "A/D",
            action: "move left/right (local -x/+x)",
        },
        Control {
            keys: "E/Q",
            action: "move down/up (local -y/+y)",
        },
        Control {
            keys: "Tab / middle click",
            action: "capture the mouse to look around (again: release)",
        },
        Control {
            keys: "mouse",
            action: "while captured: turn (up/down about local x, left/right about world y)",
        },
    ];

    /// Handles capture toggling and mouse steering of `target`. When the capture toggles, the
    /// exercise passes it on to the window with `Ctx::set_cursor_grab` (see [`Steer`]).
    pub fn input(&mut self, event: &Input, target: &mut Transform) -> Steer {
        match event {
            Input::KeyPress(Key::Tab)
            | Input::MousePress {
                button: MouseButton::Middle,
                ..
            } => {
                self.captured = !self.captured;
                Steer::Capture(self.captured)
            }
            Input::MouseMotion { dx, dy } if self.captured => {
                self.turn(target, *dx as f32, *dy as f32);
                Steer::Turned
            }
            _ => Steer::Unused,
        }
    }

    /// Turns `target` for a mouse motion of (dx, dy) pixels.
    pub fn turn(&self, target: &mut Transform, dx: f32, dy: f32) {
        // Left/right about the global y axis keeps the horizon level; up/down about the local x.
        target.rotate(Vec3::Y, -dx * self.sensitivity);
        let before = target.orientation;
        target.rotate_local(Vec3::X, -dy * self.sensitivity);
        // Past straight up or down the view would flip over and left/right would swap.
        if target.forward().y.abs() > 0.99 || target.up().y < 0.0 {
            target.orientation = before;
        }
    }

    /// Moves `target` for the keys held now over `dt` seconds; returns whether it moved.
    pub fn update(&self, keys: &HeldKeys, dt: f32, target: &mut Transform) -> bool {
        let axis = |plus: char, minus: char| keys.axis(Key::Char(plus), Key::Char(minus));
        let local = Vec3::new(axis('d', 'a'), axis('q', 'e'), axis('s', 'w'));
        if local == Vec3::ZERO {
            return false;
        }
        target.move_local(local.normalize() * self.speed * dt);
        true
    }
}

/// What [`FpsControls::input`] did with an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Steer {
    /// Not a steering event: the exercise may use it.
    Unused,
    /// The mouse turned the target.
    Turned,
    /// Capture was switched on or off: hand this to `Ctx::set_cursor_grab`, which hides and
    /// holds the cursor while steering.
    Capture(bool),
}

impl Steer {
    /// Whether the controls used the event.
    pub fn used(self) -> bool {
        self != Steer::Unused
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_camera_is_the_manuals_check() {
        let c = Camera::default();
        assert_eq!(c.transform.position, Vec3::new(3.0, 4.0, 1.0));
        let fwd = c.transform.forward();
        assert!((fwd - (-Vec3::new(3.0, 4.0, 1.0).normalize())).length() < 1e-5);
        assert_eq!(
            c.frustum_bounds(100, 100),
            [-0.5, 0.5, -0.5, 0.5, 1.0, 100.0]
        );
    }

    /// The field of view and aspect describe the bounds' frustum exactly (glam's `glFrustum`).
    #[test]
    fn perspective_is_the_frustum_of_the_bounds_and_keeps_the_aspect() {
        let c = Camera::default();
        for (w, h) in [(900, 600), (600, 900), (1, 1)] {
            let a = c.perspective_matrix(w, h);
            let [l, r, bottom, t, n, f] = c.frustum_bounds(w, h);
            let b = Mat4::frustum_rh_gl(l, r, bottom, t, n, f);
            assert!(a.abs_diff_eq(b, 1e-5), "{w}x{h}: {a} vs {b}");
        }
        let [l, r, b, t, ..] = c.frustum_bounds(1800, 900);
        assert!(((r - l) / (t - b) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn steering_turns_about_world_y_and_local_x() {
        let controls = FpsControls::default();
        let mut t = Transform::default();
        controls.turn(
            &mut t,
            -(std::f32::consts::FRAC_PI_2 / controls.sensitivity),
            0.0,
        );
        // Turning left by 90° about world y: forward (-z) becomes -x.
        assert!(
            (t.forward() - Vec3::NEG_X).length() < 1e-3,
            "{}",
            t.forward()
        );
        let before_up = t.up();
        controls.turn(&mut t, 0.0, 10.0);
        assert!(t.up().dot(before_up) < 1.0 - 1e-6);
        assert!(t.right().y.abs() < 1e-5, "pitch must not roll the horizon");
    }
}
