//! The escape kernel against fractal-core's f32 path: random views and parameters of every
//! family (proptest), colourings, tiling, and bad input.
//!
//! Without an adapter these tests say they were skipped and pass, unless
//! `FRACTAL_GPU_REQUIRE=1` is set (CI sets it, with lavapipe installed).

mod common;

use std::sync::Mutex;

use fractal_core::{
    BurningShip, Colouring, Complex64, Escape, EscapeTime, Gradient, Julia, Mandelbrot, Multibrot,
    Newton, Outcome, Palette, Stop, Tricorn, Viewport, render_escapes, render_rgba,
};
use fractal_gpu::{ColourParams, Error, EscapeKernel, GpuEscapeTime};
use proptest::prelude::*;

/// Relative distance from the decision boundary (the escape radius, or Newton's tolerance
/// around a root) within which an iterate counts as touching it: there a reassociated f32
/// addition can move the decision by one step.
const BOUNDARY_MARGIN: f64 = 1e-3;

/// Relative difference between fractal-core's f32 and f64 orbits beyond which f32 rounding
/// has visibly grown along the orbit (a chaotic or slowly escaping orbit).
const AMPLIFIED: f64 = 1e-3;

/// The largest share of samples of a full view whose escape may differ.
const MAX_DIFFERING: f64 = 0.01;

/// The worst rates seen, reported by the parity tests as they go.
static WORST: Mutex<(f64, f64)> = Mutex::new((0.0, 0.0));

fn key(e: &Escape<f32>) -> (Outcome, u32) {
    (e.outcome, e.iterations)
}

fn wide(z: fractal_core::Complex<f32>) -> Complex64 {
    Complex64::new(f64::from(z.re), f64::from(z.im))
}

/// The relative distance of an iterate from the decision boundary.
type Boundary<'a> = &'a dyn Fn(Complex64) -> f64;

/// Whether the sample at `point` is one where f32 rounding can decide its count, judged on
/// `plain` (the fractal without interior shortcuts, so bounded results end at the limit):
/// fractal-core's f64 path gives another outcome or count; or the f32 and f64 orbits have
/// drifted apart by [`AMPLIFIED`] by their last step (rounding errors grew along the orbit,
/// so the driver's own rounding can take it elsewhere); or the last iterate, or the one
/// before it, lies within [`BOUNDARY_MARGIN`] of the decision boundary.
fn ill_conditioned<F>(plain: &F, point: [f32; 2], max: u32, boundary: Boundary<'_>) -> bool
where
    F: EscapeTime<f32> + EscapeTime<f64>,
{
    let p32 = fractal_core::Complex::new(point[0], point[1]);
    let p64 = Complex64::new(f64::from(point[0]), f64::from(point[1]));
    let single = EscapeTime::<f32>::escape_with(plain, p32, max);
    let double = EscapeTime::<f64>::escape_with(plain, p64, max);
    if (single.outcome, single.iterations) != (double.outcome, double.iterations) {
        return true;
    }
    let drift = (wide(single.z) - double.z).norm() / double.z.norm().max(1.0);
    // A NaN drift (an orbit that overflowed on one side only) counts as amplified.
    if drift.is_nan() || drift > AMPLIFIED {
        return true;
    }
    let near = |z: Complex64| boundary(z).abs() < BOUNDARY_MARGIN;
    if near(double.z) {
        return true;
    }
    let n = double.iterations;
    n > 1 && near(EscapeTime::<f64>::escape_with(plain, p64, n - 1).z)
}

/// Compares the GPU's escapes of `f` over `view` with fractal-core's `render_escapes::<f32>`
/// and returns (differing share, differences at well-conditioned samples).
fn compare<F>(
    kernel: &EscapeKernel,
    f: &F,
    plain: &F,
    view: &Viewport,
    boundary: Boundary<'_>,
) -> (f64, Vec<String>)
where
    F: GpuEscapeTime + EscapeTime<f64> + Sync,
{
    let gpu = kernel.escapes(f, view).expect("the GPU renders");
    let cpu = render_escapes::<f32, _>(f, view).expect("the CPU renders");
    let max = fractal_core::render_iterations::<f32, _>(f, view);
    let (w, h) = view.sample_dims();
    let mut differing = 0usize;
    let mut unexplained = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let c = cpu.get(x, y).expect("in range");
            let g = gpu.escape(x, y).expect("in range");
            if key(c) == key(&g) {
                continue;
            }
            differing += 1;
            let p = view.sample_point(x, y);
            let point = [p.re as f32, p.im as f32];
            if !ill_conditioned(plain, point, max, boundary) {
                unexplained.push(format!(
                    "sample ({x}, {y}) at {point:?}: CPU {:?}, GPU {:?}",
                    key(c),
                    key(&g)
                ));
            }
        }
    }
    let share = differing as f64 / (f64::from(w) * f64::from(h));
    (share, unexplained)
}

/// The escape radius as the decision boundary.
fn radius(r: f64) -> impl Fn(Complex64) -> f64 {
    move |z| z.norm_sqr() / (r * r) - 1.0
}

fn check<F>(f: &F, plain: &F, view: &Viewport, boundary: Boundary<'_>) -> Result<(), TestCaseError>
where
    F: GpuEscapeTime + EscapeTime<f64> + Sync + std::fmt::Debug,
{
    let Some(kernel) = common::escape_kernel() else {
        return Ok(());
    };
    let (share, unexplained) = compare(kernel, f, plain, view, boundary);
    {
        let mut worst = WORST
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        worst.0 = worst.0.max(share);
        worst.1 += 1.0;
        eprintln!(
            "escape parity: {:.4}% of samples differ (worst so far {:.4}% over {} views)",
            share * 100.0,
            worst.0 * 100.0,
            worst.1
        );
    }
    prop_assert!(
        unexplained.is_empty(),
        "{f:?} over {view:?}: counts differ at well-conditioned samples: {:?}",
        &unexplained[..unexplained.len().min(5)]
    );
    Ok(())
}

fn view() -> impl Strategy<Value = Viewport> {
    (
        -2.0..1.0f64,
        -1.2..1.2f64,
        -3.0..0.6f64,
        prop_oneof![Just(0.0), -3.2..3.2f64],
        1u32..=2,
    )
        .prop_map(|(x, y, log_scale, rotation, n)| {
            Viewport::new(Complex64::new(x, y), 10f64.powf(log_scale), 40, 30)
                .and_then(|v| v.with_rotation(rotation))
                .and_then(|v| v.with_supersample(n))
                .expect("a valid view")
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn quadratic_families_match_the_cpu(view in view(), kind in 0..3u8, max in 16u32..400,
        derivative in any::<bool>(), interior in any::<bool>()) {
        let b = radius(fractal_core::DEFAULT_BAILOUT);
        match kind {
            0 => {
                let m = Mandelbrot::new().with_max_iterations(max)?.with_derivative(derivative);
                check(&m.with_interior_checks(interior), &m.with_interior_checks(false), &view, &b)?;
            }
            1 => {
                let m = BurningShip::new().with_max_iterations(max)?.with_derivative(derivative);
                check(&m.with_interior_checks(interior), &m.with_interior_checks(false), &view, &b)?;
            }
            _ => {
                let m = Tricorn::new().with_max_iterations(max)?.with_derivative(derivative);
                check(&m.with_interior_checks(interior), &m.with_interior_checks(false), &view, &b)?;
            }
        }
    }

    #[test]
    fn julia_sets_match_the_cpu(cx in -1.5..0.5f64, cy in -1.0..1.0f64, kind in 0..4u8,
        max in 16u32..300, scale in 0.5..3.0f64) {
        let c = Complex64::new(cx, cy);
        let view = Viewport::new(Complex64::new(0.0, 0.0), scale, 40, 30)?;
        let j = match kind {
            0 => Mandelbrot::new().with_max_iterations(max)?.julia(c)?,
            1 => { let j = BurningShip::new().with_max_iterations(max)?.julia(c)?;
                   return check(&j, &j.with_interior_checks(false), &view, &radius(j.radius())); }
            2 => { let j = Tricorn::new().with_max_iterations(max)?.julia(c)?;
                   return check(&j, &j.with_interior_checks(false), &view, &radius(j.radius())); }
            _ => { let j = Julia::multibrot(3.0, c)?.with_max_iterations(max)?;
                   return check(&j, &j.with_interior_checks(false), &view, &radius(j.radius())); }
        };
        check(&j, &j.with_interior_checks(false), &view, &radius(j.radius()))?;
    }

    // Integer powers only: the polar form's sin, cos, atan2 and pow are specified in WGSL to
    // 2⁻¹¹ absolute or 4096 ulp, far from f32 rounding, so those orbits part from the CPU's
    // within a few steps anywhere; they are held to the full-view rate below.
    #[test]
    fn multibrot_sets_match_the_cpu(view in view(), power in 2u32..=8, max in 16u32..200) {
        let power = f64::from(power);
        let m = Multibrot::new(power)?.with_max_iterations(max)?;
        check(&m, &m.with_interior_checks(false), &view, &radius(fractal_core::DEFAULT_BAILOUT))?;
    }

    #[test]
    fn newton_basins_match_the_cpu(roots in proptest::collection::vec((-1.5..1.5f64, -1.5..1.5f64), 2..6),
        relaxation in 0.6..1.4f64, max in 8u32..80) {
        let roots: Vec<Complex64> = roots.into_iter().map(|(x, y)| Complex64::new(x, y)).collect();
        // Random roots may come too close together: that is the constructor's error, not a case.
        let Ok(newton) = Newton::from_roots(&roots) else { return Ok(()) };
        let newton = newton.with_relaxation(Complex64::new(relaxation, 0.0))?.with_max_iterations(max)?;
        let view = Viewport::new(Complex64::new(0.0, 0.0), 4.0, 40, 30)?;
        let tol2 = newton.tolerance() * newton.tolerance();
        let nearest = |z: Complex64| {
            roots.iter().map(|r| (z - r).norm_sqr() / tol2 - 1.0).fold(f64::INFINITY, |a, b| if b.abs() < a.abs() { b } else { a })
        };
        check(&newton, &newton, &view, &nearest)?;
    }
}

/// The share of samples of `view` where fractal-core's own f32 and f64 paths disagree.
fn own_rate<F: EscapeTime<f32> + EscapeTime<f64> + Sync>(f: &F, view: &Viewport) -> f64 {
    let single = render_escapes::<f32, _>(f, view).expect("renders");
    let double = render_escapes::<f64, _>(f, view).expect("renders");
    let differ = single
        .as_slice()
        .iter()
        .zip(double.as_slice())
        .filter(|(a, b)| (a.outcome, a.iterations) != (b.outcome, b.iterations))
        .count();
    differ as f64 / single.as_slice().len() as f64
}

/// Full views of every family: the per-sample rule, and at most [`MAX_DIFFERING`] of the
/// samples differing overall (the polar Multibrot forms included).
#[test]
fn full_views_differ_in_at_most_one_percent() {
    let Some(kernel) = common::escape_kernel() else {
        return;
    };
    let view = |x: f64, y: f64, scale: f64| {
        Viewport::new(Complex64::new(x, y), scale, 160, 120).expect("a valid view")
    };
    let b = radius(fractal_core::DEFAULT_BAILOUT);
    let mut report = Vec::new();
    let mut run = |name: &str, share: f64, unexplained: Vec<String>, own: f64| {
        report.push(format!(
            "{name} {:.3}% (CPU f32 against f64: {:.3}%)",
            share * 100.0,
            own * 100.0
        ));
        assert!(
            unexplained.is_empty(),
            "{name}: {:?}",
            &unexplained[..unexplained.len().min(5)]
        );
        assert!(
            share <= MAX_DIFFERING,
            "{name}: {:.3}% of samples differ",
            share * 100.0
        );
    };
    let m = Mandelbrot::new().with_max_iterations(500).expect("valid");
    let (s, u) = compare(
        kernel,
        &m,
        &m.with_interior_checks(false),
        &view(-0.75, 0.0, 2.6),
        &b,
    );
    run("Mandelbrot", s, u, own_rate(&m, &view(-0.75, 0.0, 2.6)));
    let ship = BurningShip::new().with_max_iterations(300).expect("valid");
    let (s, u) = compare(
        kernel,
        &ship,
        &ship.with_interior_checks(false),
        &view(-0.4, -0.5, 2.8),
        &b,
    );
    run(
        "Burning Ship",
        s,
        u,
        own_rate(&ship, &view(-0.4, -0.5, 2.8)),
    );
    let tricorn = Tricorn::new().with_max_iterations(300).expect("valid");
    let (s, u) = compare(kernel, &tricorn, &tricorn, &view(-0.3, 0.0, 3.6), &b);
    run("Tricorn", s, u, own_rate(&tricorn, &view(-0.3, 0.0, 3.6)));
    let j = Mandelbrot::new()
        .with_max_iterations(300)
        .expect("valid")
        .julia(Complex64::new(-0.8, 0.156))
        .expect("valid");
    let rj = radius(j.radius());
    let (s, u) = compare(
        kernel,
        &j,
        &j.with_interior_checks(false),
        &view(0.0, 0.0, 2.4),
        &rj,
    );
    run(
        "Julia −0.8 + 0.156i",
        s,
        u,
        own_rate(&j, &view(0.0, 0.0, 2.4)),
    );
    for power in [3.0, 2.5, -2.0] {
        let m = Multibrot::new(power)
            .expect("valid")
            .with_max_iterations(200)
            .expect("valid");
        let (s, u) = if m.exact_power().is_some() {
            compare(
                kernel,
                &m,
                &m.with_interior_checks(false),
                &view(0.0, 0.0, 3.2),
                &b,
            )
        } else {
            // The polar form: the rate only (see multibrot_sets_match_the_cpu).
            (
                compare(kernel, &m, &m, &view(0.0, 0.0, 3.2), &b).0,
                Vec::new(),
            )
        };
        run(
            &format!("Multibrot {power}"),
            s,
            u,
            own_rate(&m, &view(0.0, 0.0, 3.2)),
        );
    }
    eprintln!("full views, samples differing: {}", report.join(", "));
}

/// The share of `values` at most `bound`.
fn share_within(values: &[f64], bound: f64) -> f64 {
    values.iter().filter(|&&v| v <= bound).count() as f64 / values.len().max(1) as f64
}

#[test]
fn smooth_counts_and_distances_match_the_cpu() {
    let Some(kernel) = common::escape_kernel() else {
        return;
    };
    let m = Mandelbrot::new().with_max_iterations(300).expect("valid");
    let view = Viewport::new(Complex64::new(-0.6, 0.1), 2.8, 64, 48).expect("valid");
    let gpu = kernel.escapes(&m, &view).expect("renders");
    let cpu = render_escapes::<f32, _>(&m, &view).expect("renders");
    let (mut smooth, mut distance) = (Vec::new(), Vec::new());
    for y in 0..48 {
        for x in 0..64 {
            let c = cpu.get(x, y).expect("in range");
            let g = gpu.escape(x, y).expect("in range");
            if key(c) != key(&g) {
                continue;
            }
            let s = EscapeTime::<f32>::smooth_iterations(&m, c);
            assert_eq!(s.is_some(), gpu.smooth(x, y).is_some(), "({x}, {y})");
            if let (Some(a), Some(b)) = (s, gpu.smooth(x, y)) {
                // Absolute: a palette moves by density · Δμ.
                smooth.push(f64::from((a - b).abs()));
            }
            if let (Some(a), Some(b)) = (c.distance_estimate(), gpu.distance(x, y)) {
                distance.push(f64::from((a - b).abs() / a.max(f32::MIN_POSITIVE)));
            }
        }
    }
    let worst = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    eprintln!(
        "smooth counts: {} compared, worst |Δμ| {:.2e}, {:.2}% within 1e-4; distance estimates: \
         worst relative {:.2e}, {:.2}% within 1e-4",
        smooth.len(),
        worst(&smooth),
        share_within(&smooth, 1e-4) * 100.0,
        worst(&distance),
        share_within(&distance, 1e-4) * 100.0
    );
    assert!(smooth.len() > 1000, "most of the view escapes");
    // Orbits whose counts agree can still have drifted (chaotic samples near the set): the
    // bulk must agree to rounding, and none may leave its band.
    assert!(share_within(&smooth, 1e-4) >= 0.99, "smooth counts");
    // Equal counts put both values in [n, n + 1).
    assert!(
        worst(&smooth) < 1.0,
        "a smooth count is off by {}",
        worst(&smooth)
    );
    assert!(share_within(&distance, 1e-3) >= 0.99, "distance estimates");
}

/// Mean absolute difference per channel (in 1/255) and the share of channels within 2/255.
fn image_difference(a: &[u8], b: &[u8]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let mut sum = 0u64;
    let mut close = 0usize;
    let mut channels = 0usize;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        for k in 0..3 {
            let d = pa[k].abs_diff(pb[k]);
            sum += u64::from(d);
            close += usize::from(d <= 2);
            channels += 1;
        }
    }
    (sum as f64 / channels as f64, close as f64 / channels as f64)
}

fn check_image<F>(kernel: &EscapeKernel, f: &F, view: &Viewport, colouring: &Colouring, what: &str)
where
    F: GpuEscapeTime + Sync,
{
    let gpu = kernel.rgba(f, view, colouring).expect("the GPU renders");
    let cpu = render_rgba::<f32, _>(f, view, colouring).expect("the CPU renders");
    let (mean, within) = image_difference(gpu.as_bytes(), cpu.as_bytes());
    eprintln!(
        "{what}: mean difference {mean:.4}/255, {:.3}% within 2/255",
        within * 100.0
    );
    assert!(mean <= 1.0, "{what}: mean difference {mean}/255");
    assert!(
        within >= 0.99,
        "{what}: only {:.2}% within 2/255",
        within * 100.0
    );
}

#[test]
fn colourings_match_the_cpu() {
    let Some(kernel) = common::escape_kernel() else {
        return;
    };
    let m = Mandelbrot::new().with_max_iterations(400).expect("valid");
    let view = Viewport::new(Complex64::new(-0.75, 0.1), 2.6, 96, 72).expect("valid");
    check_image(
        kernel,
        &m,
        &view,
        &Colouring::default(),
        "smooth, default palette",
    );
    let thin = Colouring::distance(Palette::named("fire").expect("a palette"), 1.5);
    check_image(kernel, &m, &view, &thin, "distance, fire");
    let ss = view.with_supersample(3).expect("valid");
    check_image(
        kernel,
        &m,
        &ss,
        &Colouring::default(),
        "smooth, 3×3 supersampling",
    );
    let newton = Newton::from_coefficients(&[
        Complex64::new(-1.0, 0.0),
        Complex64::new(0.0, 0.0),
        Complex64::new(0.0, 0.0),
        Complex64::new(1.0, 0.0),
    ])
    .expect("z³ − 1");
    let view = Viewport::new(Complex64::new(0.0, 0.0), 3.0, 96, 72).expect("valid");
    check_image(kernel, &newton, &view, &Colouring::newton(), "Newton roots");
}

#[test]
fn tiles_do_not_change_the_result() {
    let Some(kernel) = common::escape_kernel() else {
        return;
    };
    let gpu = kernel.context().clone();
    let small = EscapeKernel::new(&gpu)
        .expect("compiles")
        .with_tile_bytes(3 * 50 * size_of::<fractal_gpu::EscapeRecord>() as u64);
    let m = Mandelbrot::new().with_max_iterations(200).expect("valid");
    let view = Viewport::new(Complex64::new(-0.5, 0.0), 3.0, 50, 37).expect("valid");
    let whole = kernel.escapes(&m, &view).expect("renders");
    let tiled = small.escapes(&m, &view).expect("renders in 13 tiles");
    // Bit for bit (bounded orbits may carry a NaN derivative, which `==` would refuse).
    let bytes = |e: &fractal_gpu::GpuEscapes| bytemuck::cast_slice::<_, u8>(e.records()).to_vec();
    assert!(bytes(&whole) == bytes(&tiled), "tiled records differ");
    assert_eq!(whole.records().len(), tiled.records().len());
    let c = Colouring::default();
    let small = small.with_tile_bytes(4 * 50 * 5);
    let a = kernel.rgba(&m, &view, &c).expect("renders");
    let b = small.rgba(&m, &view, &c).expect("renders in 8 tiles");
    assert!(a.as_bytes() == b.as_bytes(), "tiled colours differ");
}

#[test]
fn too_many_samples_is_an_error_before_anything_is_allocated() {
    let Some(kernel) = common::escape_kernel() else {
        return;
    };
    // 4096 × 4096 pixels at 3 × 3 samples: 1.5 · 10⁸ samples, over the limit of 2²⁶.
    let view = Viewport::new(Complex64::new(0.0, 0.0), 3.0, 4096, 4096)
        .and_then(|v| v.with_supersample(3))
        .expect("a valid view");
    let m = Mandelbrot::new();
    assert!(matches!(
        kernel.escapes(&m, &view),
        Err(Error::LimitExceeded {
            what: "escape samples",
            ..
        })
    ));
}

#[test]
fn a_gradient_with_too_many_stops_is_unsupported() {
    let stops: Vec<Stop> = (0..40)
        .map(|k| Stop {
            position: k as f32 / 39.0,
            color: [0.5; 3],
        })
        .collect();
    let colouring = Colouring::smooth(Palette::Gradient(Gradient::new(stops).expect("valid")));
    assert!(matches!(
        ColourParams::new(&colouring),
        Err(Error::Unsupported(_))
    ));
}
