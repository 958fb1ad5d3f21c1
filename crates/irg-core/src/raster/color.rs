//! The colour of one raster fragment.

/// An RGBA colour with 8 bits per channel: the format of one [`Grafika`](super::Grafika) fragment
/// and of the texture the raster is uploaded into.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Color {
    /// Red channel.
    pub r: u8,
    /// Green channel.
    pub g: u8,
    /// Blue channel.
    pub b: u8,
    /// Alpha channel (the raster is drawn opaque; kept so a fragment is exactly one RGBA8 texel).
    pub a: u8,
}

impl Color {
    /// Opaque black.
    pub const BLACK: Color = Color::rgb(0, 0, 0);
    /// Opaque white.
    pub const WHITE: Color = Color::rgb(255, 255, 255);
    /// Opaque red (lab 2: a tested point outside the polygon).
    pub const RED: Color = Color::rgb(255, 0, 0);
    /// Opaque green (lab 1: the clipping border; lab 2: a point inside or on the polygon).
    pub const GREEN: Color = Color::rgb(0, 255, 0);
    /// Opaque blue ("modra", the colour of lab 1's lines).
    pub const BLUE: Color = Color::rgb(0, 0, 255);
    /// Opaque cyan.
    pub const CYAN: Color = Color::rgb(0, 255, 255);
    /// Opaque yellow.
    pub const YELLOW: Color = Color::rgb(255, 255, 0);

    /// An opaque colour from 8-bit channels.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Color {
        Color { r, g, b, a: 255 }
    }

    /// An opaque colour from channels in `[0, 1]`, the way the C++ template and GLSL write colours.
    /// Values outside the range are clamped and NaN becomes 0, so any input gives a valid colour.
    pub fn from_f32(r: f32, g: f32, b: f32) -> Color {
        Color::rgb(unit_to_u8(r), unit_to_u8(g), unit_to_u8(b))
    }

    /// The four channels in texture byte order (R, G, B, A).
    pub const fn to_array(self) -> [u8; 4] {
        [self.r, self.g, self.b, self.a]
    }

    /// Linear blend from `self` (t = 0) to `other` (t = 1), per channel; `t` is clamped to `[0, 1]`.
    /// Antialiasing uses it with the line's coverage of a fragment as `t` over the background.
    pub fn lerp(self, other: Color, t: f32) -> Color {
        let t = clamp_unit(t);
        let mix = |a: u8, b: u8| (f32::from(a) + (f32::from(b) - f32::from(a)) * t).round() as u8;
        Color {
            r: mix(self.r, other.r),
            g: mix(self.g, other.g),
            b: mix(self.b, other.b),
            a: mix(self.a, other.a),
        }
    }

    /// A hue ramp for colouring by a distance: blue at 0, through cyan, green and yellow, to red at 1.
    /// `t` is clamped to `[0, 1]`; used by lab 1's line-length colours and lab 2's distance extras.
    pub fn ramp(t: f32) -> Color {
        const STOPS: [Color; 5] = [
            Color::BLUE,
            Color::CYAN,
            Color::GREEN,
            Color::YELLOW,
            Color::RED,
        ];
        let segments = (STOPS.len() - 1) as f32;
        let s = clamp_unit(t) * segments;
        // The last stop belongs to the last segment, so t = 1 blends fully into red.
        let i = (s.floor() as usize).min(STOPS.len() - 2);
        STOPS[i].lerp(STOPS[i + 1], s - i as f32)
    }
}

impl From<Color> for [u8; 4] {
    fn from(c: Color) -> [u8; 4] {
        c.to_array()
    }
}

impl From<[u8; 4]> for Color {
    fn from([r, g, b, a]: [u8; 4]) -> Color {
        Color { r, g, b, a }
    }
}

/// Clamps to `[0, 1]`, mapping NaN to 0 (`f32::clamp` would pass NaN through).
fn clamp_unit(t: f32) -> f32 {
    if t.is_nan() {
        0.0
    } else {
        t.clamp(0.0, 1.0)
    }
}

fn unit_to_u8(v: f32) -> u8 {
    (clamp_unit(v) * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_f32_clamps_and_rounds() {
        assert_eq!(Color::from_f32(0.0, 0.5, 1.0), Color::rgb(0, 128, 255));
        assert_eq!(Color::from_f32(-1.0, 2.0, f32::NAN), Color::rgb(0, 255, 0));
        assert_eq!(Color::from_f32(0.1, 0.1, 0.1), Color::rgb(26, 26, 26));
    }

    #[test]
    fn lerp_hits_both_ends_and_the_middle() {
        let (a, b) = (Color::BLACK, Color::WHITE);
        assert_eq!(a.lerp(b, 0.0), a);
        assert_eq!(a.lerp(b, 1.0), b);
        assert_eq!(a.lerp(b, 0.5), Color::rgb(128, 128, 128));
        assert_eq!(a.lerp(b, 7.0), b);
    }

    #[test]
    fn ramp_goes_from_blue_to_red() {
        assert_eq!(Color::ramp(0.0), Color::BLUE);
        assert_eq!(Color::ramp(0.5), Color::GREEN);
        assert_eq!(Color::ramp(1.0), Color::RED);
        assert_eq!(Color::ramp(5.0), Color::RED);
        assert_eq!(Color::ramp(f32::NAN), Color::BLUE);
    }

    #[test]
    fn array_round_trip() {
        let c = Color {
            r: 1,
            g: 2,
            b: 3,
            a: 4,
        };
        assert_eq!(<[u8; 4]>::from(c), [1, 2, 3, 4]);
        assert_eq!(Color::from([1, 2, 3, 4]), c);
    }
}
