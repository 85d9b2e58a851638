//! Images compared with the tolerances, and golden images: PNGs under
//! `tests/golden/` that pin a CPU crate's output for stability (they are the CPU's pictures,
//! not an independent oracle), rewritten only when `FRACTAL_GPU_BLESS=1` is set.

use std::path::{Path, PathBuf};

use fractal_core::RgbaImage;

/// Largest mean absolute difference per channel, in 8-bit levels.
pub(crate) const MEAN: f64 = 1.0;
/// Largest difference a pixel may have in any channel and still count as close.
pub(crate) const CLOSE: u8 = 2;
/// Smallest share of close pixels.
pub(crate) const SHARE: f64 = 0.99;

/// The mean absolute difference of each channel (8-bit levels) and the share of pixels
/// within [`CLOSE`] in every channel, of two images of one size.
pub(crate) fn difference(a: &RgbaImage, b: &RgbaImage) -> ([f64; 4], f64) {
    assert_eq!((a.width(), a.height()), (b.width(), b.height()));
    let mut sum = [0u64; 4];
    let mut close = 0usize;
    for (p, q) in a
        .as_bytes()
        .chunks_exact(4)
        .zip(b.as_bytes().chunks_exact(4))
    {
        let mut near = true;
        for c in 0..4 {
            let d = p[c].abs_diff(q[c]);
            sum[c] += u64::from(d);
            near &= d <= CLOSE;
        }
        close += usize::from(near);
    }
    let n = (a.as_bytes().len() / 4).max(1) as f64;
    (sum.map(|s| s as f64 / n), close as f64 / n)
}

/// The measurements of `picture` against `reference` (`who` says which side made the
/// picture), printed, or why it fails the tolerances: a mean over [`MEAN`] in a channel, or
/// under [`SHARE`] of the pixels within [`CLOSE`].
pub(crate) fn verdict(
    name: &str,
    who: &str,
    picture: &RgbaImage,
    reference: &RgbaImage,
) -> Result<([f64; 4], f64), String> {
    if (picture.width(), picture.height()) != (reference.width(), reference.height()) {
        return Err(format!(
            "{name} ({who}): {}×{} against {}×{}",
            picture.width(),
            picture.height(),
            reference.width(),
            reference.height()
        ));
    }
    let (mean, share) = difference(picture, reference);
    eprintln!(
        "{name} ({who}): mean |Δ| per channel R {:.4} G {:.4} B {:.4} A {:.4} /255, \
         {:.3}% of pixels within {CLOSE}/255",
        mean[0],
        mean[1],
        mean[2],
        mean[3],
        share * 100.0
    );
    if let Some((c, m)) = mean.iter().enumerate().find(|(_, m)| **m > MEAN) {
        return Err(format!(
            "{name} ({who}): mean difference {m:.4}/255 in channel {c}"
        ));
    }
    if share < SHARE {
        return Err(format!(
            "{name} ({who}): only {:.3}% of pixels within {CLOSE}/255",
            share * 100.0
        ));
    }
    Ok((mean, share))
}

/// Where the golden `name` lives.
pub(crate) fn golden_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"))
}

/// Whether this run rewrites the goldens (`FRACTAL_GPU_BLESS=1`).
pub(crate) fn bless() -> bool {
    std::env::var("FRACTAL_GPU_BLESS").as_deref() == Ok("1")
}

/// Writes `image` as the golden `name` (a PNG through the `image` crate).
pub(crate) fn write_golden(name: &str, image: &RgbaImage) {
    let path = golden_path(name);
    std::fs::create_dir_all(path.parent().expect("a parent")).expect("the golden folder");
    image::save_buffer_with_format(
        &path,
        image.as_bytes(),
        image.width(),
        image.height(),
        image::ExtendedColorType::Rgba8,
        image::ImageFormat::Png,
    )
    .expect("the golden is written");
    eprintln!("{name}: blessed {}", path.display());
}

/// The golden `name`; panics, saying how to write it, when it cannot be read.
pub(crate) fn read_golden(name: &str) -> RgbaImage {
    let path = golden_path(name);
    let image = image::open(&path)
        .unwrap_or_else(|e| {
            panic!(
                "{name}: cannot read {} ({e}); run with FRACTAL_GPU_BLESS=1 to write it",
                path.display()
            )
        })
        .to_rgba8();
    RgbaImage::from_rgba8(image.width(), image.height(), image.into_raw()).expect("an image")
}
