//! `Grafika`: the magnified CPU raster of labs 1 and 2.

use super::Color;

/// Default edge of one fragment in physical window pixels: the template magnifies its raster ten
/// times so that single fragments (and the staircase of a Bresenham line) are visible.
pub const DEFAULT_FRAGMENT_PX: u32 = 10;

/// A CPU raster of `width x height` RGBA8 fragments, the lab's `Grafika` class.
///
/// Fragment `(0, 0)` is the bottom-left one and rows are stored bottom row first, the order in
/// which `glTexSubImage2D` expects texels, so [`as_bytes`](Self::as_bytes) can be uploaded as is.
/// Every change bumps [`generation`](Self::generation), so the uploader re-sends the texture only
/// when something was drawn.
#[derive(Clone, Debug)]
pub struct Grafika {
    width: u32,
    height: u32,
    pixels: Vec<[u8; 4]>,
    clear_color: Color,
    generation: u64,
}

impl Grafika {
    /// A raster of `width x height` fragments, all black; the clear colour is black as well.
    pub fn new(width: u32, height: u32) -> Grafika {
        Grafika {
            width,
            height,
            pixels: vec![Color::BLACK.to_array(); area(width, height)],
            clear_color: Color::BLACK,
            // Starts at 1 so an uploader that remembers 0 ("nothing sent yet") uploads once.
            generation: 1,
        }
    }

    /// Width in fragments.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in fragments.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Changes the size. The content is not kept: every fragment becomes the clear colour, because
    /// the exercises redraw their whole scene each frame anyway and a window resize changes what a
    /// fragment coordinate means. The allocation is reused where it is large enough.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.width = width;
        self.height = height;
        self.pixels.clear();
        self.pixels
            .resize(area(width, height), self.clear_color.to_array());
        self.touch();
    }

    /// Sets the colour [`clear`](Self::clear) fills with.
    pub fn set_clear_color(&mut self, c: Color) {
        self.clear_color = c;
    }

    /// The colour [`clear`](Self::clear) fills with.
    pub fn clear_color(&self) -> Color {
        self.clear_color
    }

    /// Fills the whole raster with the clear colour (step "obriši platno" of the lab's main loop).
    pub fn clear(&mut self) {
        self.pixels.fill(self.clear_color.to_array());
        self.touch();
    }

    /// Lights fragment `(x, y)` with colour `c`. Returns `false`, writing nothing, when the
    /// fragment lies outside the raster, so callers may draw shapes that stick out of the window.
    pub fn set_pixel(&mut self, x: i32, y: i32, c: Color) -> bool {
        match self.index(x, y) {
            Some(i) => {
                self.pixels[i] = c.to_array();
                self.touch();
                true
            }
            None => false,
        }
    }

    /// The lab's name for [`set_pixel`](Self::set_pixel): "light up a fragment".
    pub fn osvijetli_fragment(&mut self, x: i32, y: i32, c: Color) -> bool {
        self.set_pixel(x, y, c)
    }

    /// Blends `c` over fragment `(x, y)` with weight `coverage` in `[0, 1]` (0 keeps the
    /// background, 1 replaces it); antialiased lines plot with this. `false` outside the raster.
    pub fn blend_pixel(&mut self, x: i32, y: i32, c: Color, coverage: f32) -> bool {
        match self.pixel(x, y) {
            Some(old) => self.set_pixel(x, y, old.lerp(c, coverage)),
            None => false,
        }
    }

    /// The colour of fragment `(x, y)`, or `None` outside the raster.
    pub fn pixel(&self, x: i32, y: i32) -> Option<Color> {
        self.index(x, y).map(|i| Color::from(self.pixels[i]))
    }

    /// Fills fragments `x_from..=x_to` of row `y` with `c`, cut to the raster. Writes the row's
    /// sub-slice in one `slice::fill`, which is what lets a polygon fill run at memory speed.
    pub fn fill_span(&mut self, y: i32, x_from: i32, x_to: i32, c: Color) {
        if let Some((_, row)) = self.span_mut(y, x_from, x_to) {
            row.fill(c.to_array());
            self.touch();
        }
    }

    /// Like [`fill_span`](Self::fill_span) with a colour chosen per fragment by `color(x, y)`, for
    /// fills shaded by distance (lab 2's extra tasks).
    pub fn fill_span_with(
        &mut self,
        y: i32,
        x_from: i32,
        x_to: i32,
        mut color: impl FnMut(i32, i32) -> Color,
    ) {
        if let Some((x0, row)) = self.span_mut(y, x_from, x_to) {
            for (x, px) in (x0..).zip(row.iter_mut()) {
                *px = color(x, y).to_array();
            }
            self.touch();
        }
    }

    /// All fragments as RGBA8 bytes, bottom row first: ready for `glTexSubImage2D`.
    pub fn as_bytes(&self) -> &[u8] {
        self.pixels.as_flattened()
    }

    /// A counter that changes whenever the content or size changes; the uploader compares it with
    /// the value it last uploaded, so an unchanged raster is not re-sent every frame.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The template's starting background: a checkerboard of dark grey (0.1, 0.1, 0.1) and black
    /// fragments, with a bluish (0.15, 0.15, 0.2) fragment wherever both coordinates are multiples
    /// of 10, so the fragment grid can be counted on screen.
    pub fn draw_checkerboard(&mut self) {
        let grey = Color::from_f32(0.1, 0.1, 0.1).to_array();
        let marker = Color::from_f32(0.15, 0.15, 0.2).to_array();
        let black = Color::BLACK.to_array();
        let width = self.width as usize;
        if width == 0 {
            return;
        }
        for (y, row) in self.pixels.chunks_exact_mut(width).enumerate() {
            for (x, px) in row.iter_mut().enumerate() {
                *px = if x % 10 == 0 && y % 10 == 0 {
                    marker
                } else if (x + y) % 2 == 0 {
                    grey
                } else {
                    black
                };
            }
        }
        self.touch();
    }

    /// Index of fragment `(x, y)` in the bottom-row-first buffer, `None` outside the raster.
    fn index(&self, x: i32, y: i32) -> Option<usize> {
        let x = u32::try_from(x).ok().filter(|&x| x < self.width)?;
        let y = u32::try_from(y).ok().filter(|&y| y < self.height)?;
        Some(y as usize * self.width as usize + x as usize)
    }

    /// Row `y`, fragments `x_from..=x_to` cut to the raster, with the first fragment's x.
    fn span_mut(&mut self, y: i32, x_from: i32, x_to: i32) -> Option<(i32, &mut [[u8; 4]])> {
        let last = i32::try_from(self.width).unwrap_or(i32::MAX) - 1;
        let (x0, x1) = (x_from.max(0), x_to.min(last));
        if x0 > x1 {
            return None;
        }
        let start = self.index(x0, y)?;
        let len = (x1 - x0) as usize + 1;
        Some((x0, &mut self.pixels[start..start + len]))
    }

    fn touch(&mut self) {
        self.generation = self.generation.wrapping_add(1);
    }
}

/// The raster size for a window: `window_size / fragment_px` in each direction, rounded down
/// (a `fragment_px` of 0 is treated as 1).
pub fn raster_size_for_window(window_w_px: u32, window_h_px: u32, fragment_px: u32) -> (u32, u32) {
    let f = fragment_px.max(1);
    (window_w_px / f, window_h_px / f)
}

/// The fragment under a window position.
///
/// Window positions (mouse events) are physical pixels with the origin at the top-left; fragments
/// have their origin at the bottom-left and cover `fragment_px x fragment_px` physical pixels,
/// counted from the bottom-left corner of the window (a strip narrower than one fragment at the
/// top or right maps past the last fragment, where [`Grafika::set_pixel`] ignores it). Positions
/// outside the window give coordinates outside the raster rather than being clamped onto its edge.
pub fn fragment_from_window(
    px_x: f64,
    px_y: f64,
    window_height_px: u32,
    fragment_px: u32,
) -> (i32, i32) {
    let f = i64::from(fragment_px.max(1));
    // The row of physical pixels that contains the position, counted from the bottom.
    let row_from_bottom = (i64::from(window_height_px) - 1).saturating_sub(px_y.floor() as i64);
    let column = px_x.floor() as i64;
    (
        saturate(column.div_euclid(f)),
        saturate(row_from_bottom.div_euclid(f)),
    )
}

fn saturate(v: i64) -> i32 {
    v.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
}

fn area(width: u32, height: u32) -> usize {
    width as usize * height as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn new_raster_has_size_and_bytes() {
        let g = Grafika::new(4, 3);
        assert_eq!((g.width(), g.height()), (4, 3));
        assert_eq!(g.as_bytes().len(), 4 * 3 * 4);
        assert!(g.as_bytes().chunks(4).all(|px| px == [0, 0, 0, 255]));
    }

    #[test]
    fn set_pixel_outside_returns_false_and_writes_nothing() {
        let mut g = Grafika::new(4, 3);
        let before = g.as_bytes().to_vec();
        let generation = g.generation();
        for (x, y) in [(-1, 0), (0, -1), (4, 0), (0, 3), (i32::MIN, i32::MAX)] {
            assert!(!g.set_pixel(x, y, Color::RED));
            assert_eq!(g.pixel(x, y), None);
        }
        assert_eq!(g.as_bytes(), &before[..]);
        assert_eq!(g.generation(), generation);
        assert!(g.osvijetli_fragment(3, 2, Color::RED));
        assert_eq!(g.pixel(3, 2), Some(Color::RED));
    }

    #[test]
    fn bytes_start_with_the_bottom_row() {
        let mut g = Grafika::new(3, 2);
        g.set_pixel(0, 0, Color::RED);
        g.set_pixel(2, 1, Color::BLUE);
        let b = g.as_bytes();
        assert_eq!(&b[0..4], &[255, 0, 0, 255]);
        assert_eq!(&b[(3 + 2) * 4..(3 + 3) * 4], &[0, 0, 255, 255]);
    }

    #[test]
    fn generation_changes_only_on_writes() {
        let mut g = Grafika::new(2, 2);
        let g0 = g.generation();
        assert_ne!(g0, 0);
        g.clear();
        let g1 = g.generation();
        assert_ne!(g1, g0);
        g.fill_span(5, 0, 1, Color::RED);
        assert_eq!(g.generation(), g1);
        g.set_pixel(1, 1, Color::RED);
        assert_ne!(g.generation(), g1);
    }

    #[test]
    fn clear_and_resize_use_the_clear_colour() {
        let mut g = Grafika::new(2, 2);
        g.set_clear_color(Color::WHITE);
        assert_eq!(g.clear_color(), Color::WHITE);
        g.clear();
        assert_eq!(g.pixel(1, 1), Some(Color::WHITE));
        g.set_pixel(0, 0, Color::RED);
        g.resize(3, 1);
        assert_eq!((g.width(), g.height(), g.as_bytes().len()), (3, 1, 12));
        assert!((0..3).all(|x| g.pixel(x, 0) == Some(Color::WHITE)));
        g.resize(0, 5);
        assert!(g.as_bytes().is_empty());
        assert!(!g.set_pixel(0, 0, Color::RED));
        g.draw_checkerboard();
        g.fill_span(0, 0, 10, Color::RED);
    }

    #[test]
    fn fill_span_is_cut_to_the_raster() {
        let mut g = Grafika::new(5, 2);
        g.fill_span(1, -3, 2, Color::RED);
        g.fill_span(0, 3, 100, Color::GREEN);
        g.fill_span(0, 2, 1, Color::BLUE);
        let row1: Vec<_> = (0..5).map(|x| g.pixel(x, 1).unwrap()).collect();
        let row0: Vec<_> = (0..5).map(|x| g.pixel(x, 0).unwrap()).collect();
        let (r, k, gr) = (Color::RED, Color::BLACK, Color::GREEN);
        assert_eq!(row1, [r, r, r, k, k]);
        assert_eq!(row0, [k, k, k, gr, gr]);
        g.fill_span_with(0, -1, 1, |x, y| Color::rgb(x as u8, y as u8, 7));
        assert_eq!(g.pixel(1, 0), Some(Color::rgb(1, 0, 7)));
    }

    #[test]
    fn blend_mixes_with_the_background() {
        let mut g = Grafika::new(1, 1);
        assert!(g.blend_pixel(0, 0, Color::WHITE, 0.5));
        assert_eq!(g.pixel(0, 0), Some(Color::rgb(128, 128, 128)));
        assert!(!g.blend_pixel(1, 0, Color::WHITE, 0.5));
    }

    #[test]
    fn checkerboard_matches_the_template() {
        let mut g = Grafika::new(21, 12);
        g.draw_checkerboard();
        let marker = Color::from_f32(0.15, 0.15, 0.2);
        let grey = Color::from_f32(0.1, 0.1, 0.1);
        assert_eq!(g.pixel(0, 0), Some(marker));
        assert_eq!(g.pixel(10, 10), Some(marker));
        assert_eq!(g.pixel(20, 0), Some(marker));
        assert_eq!(g.pixel(1, 0), Some(Color::BLACK));
        assert_eq!(g.pixel(2, 0), Some(grey));
        assert_eq!(g.pixel(1, 1), Some(grey));
        assert_eq!(g.pixel(10, 1), Some(Color::BLACK));
    }

    #[test]
    fn window_positions_map_to_bottom_left_fragments() {
        // 800x600 window, 10-pixel fragments: an 80x60 raster.
        assert_eq!(raster_size_for_window(800, 600, 10), (80, 60));
        assert_eq!(raster_size_for_window(805, 609, 10), (80, 60));
        assert_eq!(raster_size_for_window(7, 3, 0), (7, 3));
        assert_eq!(fragment_from_window(0.0, 0.0, 600, 10), (0, 59));
        assert_eq!(fragment_from_window(9.9, 599.5, 600, 10), (0, 0));
        assert_eq!(fragment_from_window(10.0, 589.0, 600, 10), (1, 1));
        assert_eq!(fragment_from_window(799.0, 590.0, 600, 10), (79, 0));
        assert_eq!(fragment_from_window(-0.5, 600.5, 600, 10), (-1, -1));
        assert_eq!(fragment_from_window(3.0, 3.0, 600, 0), (3, 596));
        assert_eq!(fragment_from_window(f64::NAN, 1e300, 600, 10).0, 0);
        assert_eq!(
            fragment_from_window(1e300, -1e300, 600, 10),
            (i32::MAX, i32::MAX)
        );
    }
}
