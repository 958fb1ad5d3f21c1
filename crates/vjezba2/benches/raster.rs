//! The raster of labs 1 and 2 against the memory-bandwidth limit measured in the same run, on a
//! 1920x1080 raster: lab 1's Bresenham lines against the same number of plain stores to the same
//! fragments, and lab 2's convex fill of a polygon covering most of the raster against
//! `slice::fill` of a buffer of the same size (and the raster's own clear). It lives in lab 2's
//! crate because lab 2 builds on lab 1's lines. Besides criterion's groups it prints the ratios
//! from a short timing loop.

use criterion::{criterion_group, Criterion, Throughput};
use irg_core::glam::IVec2;
use irg_core::raster::{Color, Grafika};
use std::hint::black_box;
use std::time::{Duration, Instant};
use vjezba1::{bresenham_float, bresenham_int, ClipRect};
use vjezba2::{fill_convex, fill_polygon};

const W: u32 = 1920;
const H: u32 = 1080;
const LINES: usize = 2000;

/// Deterministic long lines: xorshift endpoints, kept when at least 800 fragments long.
fn random_lines() -> Vec<(IVec2, IVec2)> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = |n: u32| {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % u64::from(n)) as i32
    };
    let mut lines = Vec::with_capacity(LINES);
    while lines.len() < LINES {
        let a = IVec2::new(next(W), next(H));
        let b = IVec2::new(next(W), next(H));
        if (b - a).abs().max_element() >= 800 {
            lines.push((a, b));
        }
    }
    lines
}

/// Fragment indices the lines light, in drawing order, for the plain-store baseline.
fn line_indices(lines: &[(IVec2, IVec2)]) -> Vec<usize> {
    let mut idx = Vec::new();
    for &(a, b) in lines {
        bresenham_int(a, b, None, |x, y| {
            idx.push(y as usize * W as usize + x as usize)
        });
    }
    idx
}

/// The integer Bresenham into the raster, one `set_pixel` per fragment.
fn draw_lines(g: &mut Grafika, lines: &[(IVec2, IVec2)]) {
    for &(a, b) in lines {
        bresenham_int(a, b, None, |x, y| {
            g.set_pixel(x, y, Color::BLUE);
        });
    }
}

fn plain_stores(buf: &mut [[u8; 4]], idx: &[usize]) {
    let c = Color::BLUE.to_array();
    for &i in idx {
        buf[i] = c;
    }
}

/// An octagon inset 20 fragments from the raster's border: about 90% of its fragments.
fn big_polygon() -> Vec<IVec2> {
    let (w, h, m, k) = (W as i32 - 1, H as i32 - 1, 20, 150);
    [
        (m + k, m),
        (w - m - k, m),
        (w - m, m + k),
        (w - m, h - m - k),
        (w - m - k, h - m),
        (m + k, h - m),
        (m, h - m - k),
        (m, m + k),
    ]
    .into_iter()
    .map(|(x, y)| IVec2::new(x, y))
    .collect()
}

/// Best time of a few batches: the least disturbed measurement of `f`.
fn best_time(mut f: impl FnMut()) -> Duration {
    (0..15)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..4 {
                f();
            }
            t.elapsed() / 4
        })
        .min()
        .unwrap_or_default()
}

fn print_line_ratios() {
    let mut g = Grafika::new(W, H);
    let lines = random_lines();
    let idx = line_indices(&lines);
    let mut buf = vec![[0u8; 4]; W as usize * H as usize];
    let bres = best_time(|| draw_lines(&mut g, black_box(&lines)));
    let stores = best_time(|| plain_stores(black_box(&mut buf), black_box(&idx)));
    let n = idx.len() as f64;
    let per_s = |n: f64, t: Duration| n / t.as_secs_f64();
    println!(
        "bresenham: {:.0} Mfragments/s, plain stores: {:.0} Mstores/s, bresenham/stores ratio: {:.2}",
        per_s(n, bres) / 1e6,
        per_s(n, stores) / 1e6,
        stores.as_secs_f64() / bres.as_secs_f64()
    );
}

fn print_fill_ratios() {
    let poly = big_polygon();
    let mut g = Grafika::new(W, H);
    let mut bytes = vec![0u8; W as usize * H as usize * 4];
    let mut filled = 0usize;
    fill_convex(&poly, Some(ClipRect::from_size(W, H)), |_, a, b| {
        filled += (b - a + 1) as usize
    })
    .unwrap();
    let fill = best_time(|| fill_polygon(&mut g, black_box(&poly), Color::RED).unwrap());
    let clear = best_time(|| g.clear());
    let memset = best_time(|| black_box(&mut bytes[..]).fill(black_box(7)));
    let total = (W * H) as f64;
    let per_s = |n: f64, t: Duration| n / t.as_secs_f64();
    println!(
        "polygon fill: {filled} of {total} fragments in {fill:?}; clear (slice fill) {clear:?}; memset {memset:?}"
    );
    println!(
        "fill/memset ratio: {:.2} (fragments per second; time ratio memset/fill {:.2}), fill/clear ratio: {:.2}",
        per_s(filled as f64, fill) / per_s(total, memset),
        memset.as_secs_f64() / fill.as_secs_f64(),
        per_s(filled as f64, fill) / per_s(total, clear),
    );
}

fn bench_lines(c: &mut Criterion) {
    let lines = random_lines();
    let idx = line_indices(&lines);
    let mut g = Grafika::new(W, H);
    let mut buf = vec![[0u8; 4]; W as usize * H as usize];
    let mut group = c.benchmark_group("lines");
    group.throughput(Throughput::Elements(idx.len() as u64));
    group.bench_function("bresenham_int_grafika", |b| {
        b.iter(|| draw_lines(&mut g, black_box(&lines)))
    });
    group.bench_function("bresenham_float_plot", |b| {
        b.iter(|| {
            for &(p, q) in black_box(&lines) {
                bresenham_float(p, q, None, |x, y| {
                    g.set_pixel(x, y, Color::BLUE);
                });
            }
        })
    });
    group.bench_function("plain_stores", |b| {
        b.iter(|| plain_stores(black_box(&mut buf), black_box(&idx)))
    });
    group.finish();
}

fn bench_fill(c: &mut Criterion) {
    let poly = big_polygon();
    let mut g = Grafika::new(W, H);
    let mut bytes = vec![0u8; W as usize * H as usize * 4];
    let mut group = c.benchmark_group("fill_1920x1080");
    // The whole raster's bytes for all three, so the polygon's figure is "as if it covered all".
    group.throughput(Throughput::Bytes(bytes.len() as u64));
    group.bench_function("convex_polygon", |b| {
        b.iter(|| fill_polygon(&mut g, black_box(&poly), Color::RED).unwrap())
    });
    group.bench_function("clear_slice_fill", |b| b.iter(|| g.clear()));
    group.bench_function("memset", |b| {
        b.iter(|| black_box(&mut bytes[..]).fill(black_box(7)))
    });
    group.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20)
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench_lines, bench_fill
}

fn main() {
    print_line_ratios();
    print_fill_ratios();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
