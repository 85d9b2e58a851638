//! Rendering: golden value-stability checksums per family, thread-count determinism, and the
//! size limits.

use fractal_core::{
    BurningShip, Colouring, Complex64, Error, EscapeTime, MAX_ESCAPE_SAMPLES, Mandelbrot,
    Multibrot, Newton, Palette, Real, Tricorn, Viewport, render_escapes, render_rgba,
};

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

/// FNV-1a, 64 bit: a checksum that any change of a single byte changes.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn checksum<T: Real, F: EscapeTime<T> + Sync>(
    f: &F,
    view: &Viewport,
    colouring: &Colouring,
) -> u64 {
    fnv1a(render_rgba::<T, _>(f, view, colouring).unwrap().as_bytes())
}

/// Golden tests: the values below were produced by this code (not by an outside oracle) and
/// pin its output, so that any change to iteration, colouring or sampling is seen and
/// announced in review. Update them only together with a note saying why the picture changed.
#[test]
fn golden_checksums_per_family() {
    let view = Viewport::new(c(-0.5, 0.0), 3.0, 64, 48).unwrap();
    let smooth = Colouring::smooth(Palette::named("classic").unwrap());
    let distance = Colouring::distance(Palette::named("fire").unwrap(), 1.0);
    let m = Mandelbrot::new().with_max_iterations(300).unwrap();
    let julia = m.julia(c(-0.8, 0.156)).unwrap();
    let ship = BurningShip::new().with_max_iterations(300).unwrap();
    let tricorn = Tricorn::new().with_max_iterations(300).unwrap();
    let multi = Multibrot::new(3.0)
        .unwrap()
        .with_max_iterations(300)
        .unwrap();
    let newton = Newton::from_roots(&[
        c(1.0, 0.0),
        c(-0.5, 0.866_025_403_784_438_6),
        c(-0.5, -0.866_025_403_784_438_6),
    ])
    .unwrap()
    .with_max_iterations(64)
    .unwrap();
    let ss = view.with_supersample(2).unwrap();
    let got = [
        ("mandelbrot f64", checksum::<f64, _>(&m, &view, &smooth)),
        ("mandelbrot f32", checksum::<f32, _>(&m, &view, &smooth)),
        (
            "mandelbrot distance",
            checksum::<f64, _>(&m, &view, &distance),
        ),
        ("mandelbrot 2x2", checksum::<f64, _>(&m, &ss, &smooth)),
        ("julia", checksum::<f64, _>(&julia, &view, &smooth)),
        ("burning ship", checksum::<f64, _>(&ship, &view, &smooth)),
        ("tricorn", checksum::<f64, _>(&tricorn, &view, &smooth)),
        ("multibrot 3", checksum::<f64, _>(&multi, &view, &smooth)),
        (
            "newton",
            checksum::<f64, _>(&newton, &view, &Colouring::newton()),
        ),
    ];
    let expected: [u64; 9] = [
        0xcc97_7a07_8cb1_6139,
        0x890d_02c5_d700_494d,
        0x0606_72c7_4229_c909,
        0x55a4_646d_03e7_1279,
        0xc001_db90_ad92_3648,
        0xdb62_5bd2_3c4f_1d8a,
        0xb34c_1d49_aa2d_16b1,
        0x1991_4fdd_b498_51e1,
        0x24c5_d463_3ed9_cb94,
    ];
    let report: Vec<String> = got.iter().map(|(n, g)| format!("{n}: {g:#018x}")).collect();
    let values: Vec<u64> = got.iter().map(|(_, g)| *g).collect();
    assert_eq!(values, expected, "checksums now:\n{}", report.join("\n"));
}

#[test]
fn output_is_identical_on_one_thread_and_many() {
    let view = Viewport::new(c(-0.743_643_887, 0.131_825_904), 0.01, 96, 64)
        .unwrap()
        .with_supersample(2)
        .unwrap();
    let m = Mandelbrot::new().with_max_iterations(2000).unwrap();
    let colouring = Colouring::distance(Palette::default(), 1.0);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let image = render_rgba::<f64, _>(&m, &view, &colouring).unwrap();
                let escapes = render_escapes::<f32, _>(&m, &view).unwrap();
                (image, escapes)
            })
    };
    let (one_image, one_escapes) = on(1);
    for threads in [2, 3, 8] {
        let (image, escapes) = on(threads);
        assert_eq!(image, one_image, "{threads} threads");
        assert_eq!(escapes, one_escapes, "{threads} threads");
    }
}

#[test]
fn escape_buffers_over_the_limit_are_refused_before_allocating() {
    // 4096² × 4² samples = 2^28 > MAX_ESCAPE_SAMPLES = 2^26.
    let view = Viewport::new(c(0.0, 0.0), 1.0, 4096, 4096)
        .unwrap()
        .with_supersample(4)
        .unwrap();
    let (w, h) = view.sample_dims();
    assert!(u64::from(w) * u64::from(h) > MAX_ESCAPE_SAMPLES);
    let m = Mandelbrot::new();
    assert!(matches!(
        render_escapes::<f64, _>(&m, &view),
        Err(Error::InvalidSize { .. })
    ));
}

#[test]
fn escape_buffer_rows_follow_the_viewport() {
    let view = Viewport::new(c(0.0, 0.0), 4.0, 8, 4)
        .unwrap()
        .with_supersample(2)
        .unwrap();
    let m = Mandelbrot::new().with_max_iterations(50).unwrap();
    let buf = render_escapes::<f64, _>(&m, &view).unwrap();
    assert_eq!((buf.width(), buf.height()), (16, 8));
    for sy in 0..8 {
        for sx in 0..16 {
            let direct = EscapeTime::<f64>::escape_with(&m, view.sample_point(sx, sy), 50);
            let got = buf.get(sx, sy).unwrap();
            assert_eq!(
                (got.outcome, got.iterations),
                (direct.outcome, direct.iterations)
            );
        }
    }
    assert!(buf.get(16, 0).is_none());
}
