//! The gallery: a list of [`Entry`]s, each rendered to `NAME.png`, and an `index.html` that
//! shows every picture with the parameters that made it.
//!
//! To add a picture, push another [`Entry`] onto the gallery's list: escape-time fractals
//! through [`Entry::escape_time`], anything else through [`Entry::new`] with a render closure
//! and its own parameter table.

use std::error::Error;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use fractal_core::{Colouring, Complex64, EscapeTime, RgbaImage, Viewport, render_iterations};
use fractal_gpu::{GpuContext, GpuEscapeTime};

use crate::gpu::{Backend, f32_is_enough};

use crate::{Context, describe_colouring, render_with_progress};

/// Renders one picture of the gallery on the given backend (escape-time entries and those
/// made with [`Entry::with_gpu`] use it).
pub type RenderFn = Box<dyn Fn(Backend) -> Result<RgbaImage, Box<dyn Error>>>;

/// One picture of the gallery.
pub struct Entry {
    /// File stem of the image (`NAME.png`); letters, digits and `-` only.
    pub name: String,
    /// Heading shown above the picture.
    pub title: String,
    /// A sentence or two about what the picture shows.
    pub description: String,
    /// The parameters shown in the table under the picture, in order.
    pub params: Vec<(String, String)>,
    /// The view, for escape-time entries (which the GPU can render).
    gpu_view: Option<Viewport>,
    /// Whether the entry renders on the GPU whenever the backend is one ([`Entry::with_gpu`]).
    gpu_always: bool,
    render: RenderFn,
}

impl std::fmt::Debug for Entry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Entry")
            .field("name", &self.name)
            .field("title", &self.title)
            .field("params", &self.params)
            .finish_non_exhaustive()
    }
}

impl Entry {
    /// An entry drawn by `render`, with an empty parameter table (add rows with
    /// [`param`](Self::param)).
    pub fn new(
        name: impl Into<String>,
        title: impl Into<String>,
        render: impl Fn() -> Result<RgbaImage, Box<dyn Error>> + 'static,
    ) -> Self {
        Self::drawn_by(name, title, false, Box::new(move |_| render()))
    }

    /// An entry drawn by `gpu` on the GPU backend's context, and by `cpu` on the CPU backend,
    /// with an empty parameter table.
    pub fn with_gpu(
        name: impl Into<String>,
        title: impl Into<String>,
        cpu: impl Fn() -> Result<RgbaImage, Box<dyn Error>> + 'static,
        gpu: impl Fn(&GpuContext) -> Result<RgbaImage, Box<dyn Error>> + 'static,
    ) -> Self {
        let render = move |backend| match backend {
            Backend::Gpu(kernel) => gpu(kernel.context()),
            Backend::Cpu => cpu(),
        };
        Self::drawn_by(name, title, true, Box::new(render))
    }

    /// An entry with no description, parameters or view, drawn by `render`.
    fn drawn_by(
        name: impl Into<String>,
        title: impl Into<String>,
        gpu_always: bool,
        render: RenderFn,
    ) -> Self {
        Self {
            name: name.into(),
            title: title.into(),
            description: String::new(),
            params: Vec::new(),
            gpu_view: None,
            gpu_always,
            render,
        }
    }

    /// An escape-time fractal in `view`, coloured with `colouring` (whose palette is called
    /// `palette`). The table lists `family`, the centre, zoom, rotation (when not 0), the
    /// iteration limit, the colouring and the size.
    pub fn escape_time<F>(
        name: impl Into<String>,
        title: impl Into<String>,
        family: impl Into<String>,
        fractal: F,
        view: Viewport,
        palette: &str,
        colouring: Colouring,
    ) -> Self
    where
        F: EscapeTime<f64> + GpuEscapeTime + Sync + 'static,
    {
        let name = name.into();
        let iterations = match EscapeTime::<f64>::iteration_limit(&fractal) {
            Some(n) => n.to_string(),
            None => format!(
                "{} (automatic)",
                render_iterations::<f64, _>(&fractal, &view)
            ),
        };
        let c = view.center();
        let mut params = vec![
            ("family".to_owned(), family.into()),
            ("centre".to_owned(), format_complex(c)),
            ("zoom".to_owned(), format_number(view.zoom())),
        ];
        if view.rotation() != 0.0 {
            params.push((
                "rotation".to_owned(),
                format!("{}°", format_number(view.rotation().to_degrees())),
            ));
        }
        params.push(("iterations".to_owned(), iterations));
        params.push((
            "colouring".to_owned(),
            describe_colouring(palette, &colouring),
        ));
        let n = view.supersample();
        params.push((
            "size".to_owned(),
            if n > 1 {
                format!("{}×{}, {n}×{n} supersampling", view.width(), view.height())
            } else {
                format!("{}×{}", view.width(), view.height())
            },
        ));
        let label = name.clone();
        let render = move |backend: Backend| match backend {
            Backend::Gpu(kernel) if f32_is_enough(&view) => kernel
                .rgba(&fractal, &view, &colouring)
                .map_err(Box::<dyn Error>::from),
            _ => render_with_progress(&label, &fractal, &view, &colouring)
                .map_err(Box::<dyn Error>::from),
        };
        Self {
            name,
            title: title.into(),
            description: String::new(),
            params,
            gpu_view: Some(view),
            gpu_always: false,
            render: Box::new(render),
        }
    }

    /// The entry with `description`.
    #[must_use]
    pub fn describe(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }

    /// The entry with one more row in its parameter table.
    #[must_use]
    pub fn param(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.params.push((key.into(), value.into()));
        self
    }

    /// Renders the picture on `backend` (escape-time entries whose view f32 resolves, and
    /// entries made with [`Entry::with_gpu`]) or on the CPU.
    ///
    /// # Errors
    /// Whatever the render closure returns.
    pub fn render(&self, backend: Backend) -> Result<RgbaImage, Box<dyn Error>> {
        (self.render)(backend)
    }

    /// Where [`render`](Self::render) draws this entry on `backend`.
    pub fn rendered_on(&self, backend: Backend) -> String {
        match (backend, &self.gpu_view) {
            (Backend::Gpu(_), _) if self.gpu_always => backend.describe(),
            (Backend::Gpu(_), Some(view)) if f32_is_enough(view) => backend.describe(),
            (Backend::Gpu(_), Some(_)) => "CPU (f64: the zoom is too deep for f32)".to_owned(),
            _ => "CPU".to_owned(),
        }
    }
}

/// A rendered entry: where its image went and how long it took.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// The image's file name inside the output folder.
    pub file: String,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Time spent rendering.
    pub elapsed: Duration,
    /// Where it was rendered ([`Entry::rendered_on`]).
    pub on: String,
}

/// Renders every entry into `out_dir/NAME.png` (creating the folder), the escape-time ones on
/// `backend`, printing each file as it is written, then writes `out_dir/index.html` and
/// returns its absolute path.
///
/// # Errors
/// An entry whose name is not letters, digits and `-`, or two entries with the same name;
/// the first render error; I/O errors creating the folder or writing a file.
pub fn render_all(
    entries: &[Entry],
    out_dir: &Path,
    backend: Backend,
) -> Result<PathBuf, Box<dyn Error>> {
    for (i, e) in entries.iter().enumerate() {
        let valid = !e.name.is_empty()
            && e.name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '-');
        if !valid {
            return Err(format!(
                "gallery entry name `{}` is not letters, digits and -",
                e.name
            )
            .into());
        }
        if entries[..i].iter().any(|o| o.name == e.name) {
            return Err(format!("two gallery entries are named `{}`", e.name).into());
        }
    }
    fs::create_dir_all(out_dir)
        .map_err(|e| Context::new(format!("cannot create {}", out_dir.display()), e))?;
    let mut rendered = Vec::with_capacity(entries.len());
    for entry in entries {
        let start = Instant::now();
        let image = entry
            .render(backend)
            .map_err(|e| Context::new(format!("rendering `{}` failed", entry.name), e))?;
        let elapsed = start.elapsed();
        let file = format!("{}.png", entry.name);
        let path = out_dir.join(&file);
        image
            .save_png(&path)
            .map_err(|e| Context::new(format!("cannot write {}", path.display()), e))?;
        let on = entry.rendered_on(backend);
        println!(
            "wrote {} ({:.2} s, {on})",
            path.display(),
            elapsed.as_secs_f64()
        );
        rendered.push(Rendered {
            file,
            width: image.width(),
            height: image.height(),
            elapsed,
            on,
        });
    }
    let index = out_dir.join("index.html");
    fs::write(&index, index_html(entries, &rendered))
        .map_err(|e| Context::new(format!("cannot write {}", index.display()), e))?;
    Ok(std::path::absolute(&index).unwrap_or(index))
}

/// The gallery page: every entry's picture with its title, description and parameter
/// table. `rendered[i]` belongs to `entries[i]`.
pub fn index_html(entries: &[Entry], rendered: &[Rendered]) -> String {
    let mut html = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>fractal gallery</title>\n<style>\n\
         body { font-family: system-ui, sans-serif; background: #111; color: #ddd; margin: 2em; }\n\
         h1 { font-weight: 400; }\n\
         main { display: grid; gap: 2em;\n\
                grid-template-columns: repeat(auto-fill, minmax(420px, 1fr)); }\n\
         figure { margin: 0; background: #1b1b1b; padding: 1em; border-radius: 6px; }\n\
         img { width: 100%; height: auto; display: block; }\n\
         h2 { font-size: 1.1em; margin: 0.8em 0 0.3em; }\n\
         p { margin: 0.3em 0 0.6em; color: #bbb; }\n\
         table { border-collapse: collapse; font-size: 0.9em; }\n\
         th { text-align: left; padding: 0.15em 1em 0.15em 0; color: #999; font-weight: 400; }\n\
         td { font-family: ui-monospace, monospace; }\n\
         </style>\n</head>\n<body>\n<h1>fractal gallery</h1>\n\
         <p>Rendered by <code>cargo run --release --example gallery</code>.</p>\n<main>\n",
    );
    for (entry, r) in entries.iter().zip(rendered) {
        let _ = write!(
            html,
            "<figure id=\"{name}\">\n<a href=\"{file}\"><img src=\"{file}\" width=\"{w}\" \
             height=\"{h}\" alt=\"{title}\"></a>\n<figcaption>\n<h2>{title}</h2>\n",
            name = escape(&entry.name),
            file = escape(&r.file),
            w = r.width,
            h = r.height,
            title = escape(&entry.title),
        );
        if !entry.description.is_empty() {
            let _ = writeln!(html, "<p>{}</p>", escape(&entry.description));
        }
        html.push_str("<table>\n");
        for (key, value) in &entry.params {
            let _ = writeln!(
                html,
                "<tr><th>{}</th><td>{}</td></tr>",
                escape(key),
                escape(value)
            );
        }
        let _ = writeln!(
            html,
            "<tr><th>render time</th><td>{:.2} s</td></tr>\n<tr><th>rendered on</th><td>{}</td></tr>",
            r.elapsed.as_secs_f64(),
            escape(&r.on)
        );
        html.push_str("</table>\n</figcaption>\n</figure>\n");
    }
    html.push_str("</main>\n</body>\n</html>\n");
    html
}

/// `x` rounded to 11 significant digits and written in the shortest form that reads back as
/// that value: derived numbers (a zoom computed from a scale) print as `600`, not
/// `599.9999999999999`.
pub fn format_number(x: f64) -> String {
    let rounded = format!("{x:.10e}").parse::<f64>().unwrap_or(x);
    format!("{rounded}")
}

/// `z` as `re ± im i`, each part exactly (shortest round-trip form), e.g. `-0.75 + 0.1i`.
pub fn format_complex(z: Complex64) -> String {
    let sign = if z.im.is_sign_negative() { '-' } else { '+' };
    format!("{} {sign} {}i", z.re, z.im.abs())
}

/// `text` with the characters that are special in HTML replaced by entities.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(ch),
        }
    }
    out
}
