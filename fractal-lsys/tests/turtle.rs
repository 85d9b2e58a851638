//! The 2D turtle against geometry whose answers are known: Koch curves, the dragon curve,
//! closed polygons, bracket algebra, SVG structure, and every kind of bad input.

use fractal_lsys::{
    Drawing2, Error, Module, SvgStyle, Turtle2, TurtleLimits, TurtlePalette, TurtleSettings2, Word,
};
use glam::DVec2;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;

mod common;
use common::{Broken, PLANT_1_24D, modules, rewrite};

fn turtle(angle: f64) -> Turtle2 {
    Turtle2::new(TurtleSettings2 {
        angle,
        ..TurtleSettings2::default()
    })
    .expect("valid settings")
}

fn draw(angle: f64, word: &str) -> Drawing2 {
    turtle(angle)
        .interpret(&Word::from_symbols(word))
        .expect("valid word")
}

fn close(a: DVec2, b: DVec2, tol: f64) -> bool {
    (a - b).length() <= tol
}

#[test]
fn koch_curve_has_5_to_the_n_segments_and_ends_at_3_to_the_n() {
    // F -> F+F-F-F+F with δ = 90°: every F is replaced by a path whose net displacement is
    // 3 steps forward, so F after n steps spans (3^n, 0).
    for n in 0..=6 {
        let w = rewrite("F", &[('F', "F+F-F-F+F")], n);
        let d = draw(90.0, &w);
        assert_eq!(d.segments().len(), 5usize.pow(n as u32));
        let end = d.end_state().position;
        assert_eq!(end, DVec2::new(3f64.powi(n as i32), 0.0), "n = {n}");
        // The curve never dips below the x axis and rises to (3^n - 1) / 2.
        let b = d.bounds().expect("segments");
        assert_eq!(b.min.y, 0.0);
        assert_eq!(b.max.y, (3f64.powi(n as i32) - 1.0) / 2.0);
    }
}

#[test]
fn classic_koch_curve_at_60_degrees_ends_at_3_to_the_n() {
    // F -> F+F--F+F with δ = 60° (von Koch 1904): net displacement 3 per step.
    for n in 0..=6 {
        let w = rewrite("F", &[('F', "F+F--F+F")], n);
        let d = draw(60.0, &w);
        assert_eq!(d.segments().len(), 4usize.pow(n as u32));
        let end = d.end_state().position;
        let expect = DVec2::new(3f64.powi(n as i32), 0.0);
        assert!(close(end, expect, 1e-9 * expect.x), "n = {n}: {end}");
    }
}

#[test]
fn quadratic_koch_island_closes() {
    // ABOP Fig. 1.7a: ω = F-F-F-F, F -> F-F+F+FF-F-F+F, δ = 90°: a closed curve of
    // 4·8^n segments.
    for n in 0..=3 {
        let w = rewrite("F-F-F-F", &[('F', "F-F+F+FF-F-F+F")], n);
        let d = draw(90.0, &w);
        assert_eq!(d.segments().len(), 4 * 8usize.pow(n as u32));
        assert_eq!(d.end_state().position, DVec2::ZERO);
        assert_eq!(d.polyline_count(), 1);
    }
}

#[test]
fn words_of_chars_draw_as_words_of_bytes() {
    // ABOP prints `−` (U+2212) for `-`, and symbols that are not commands (here `x` and
    // `Ω`) do nothing: the quadratic Koch island drawn from a word stored as `char`s is the
    // closed curve of 4·8² segments that the ASCII word gives.
    let ascii = rewrite("F-F-F-F", &[('F', "F-F+Fx+FF-F-F+F")], 2);
    let unicode = rewrite(
        "F\u{2212}F-F-F",
        &[('F', "F\u{2212}F+F\u{3a9}+FF-F-F+F")],
        2,
    );
    let (a, u) = (Word::from_symbols(&ascii), Word::from_symbols(&unicode));
    assert!(a.as_ascii().is_some() && u.as_ascii().is_none());
    let (da, du) = (draw(90.0, &ascii), draw(90.0, &unicode));
    assert_eq!(du.segments().len(), 4 * 8 * 8);
    assert_eq!(du.end_state().position, DVec2::ZERO);
    assert_eq!(da.segments(), du.segments());
}

#[test]
fn dragon_curve_draws_with_two_symbols() {
    // ABOP Fig. 1.10b with Fl, Fr written L, R: L -> L+R+, R -> -L-R, δ = 90°. The dragon
    // of order n has 2^n unit segments, never runs along an edge twice, and ends at
    // (1 + i)^n.
    let t = Turtle2::new(TurtleSettings2 {
        draw: vec!['L', 'R'],
        ..TurtleSettings2::default()
    })
    .unwrap();
    let (mut re, mut im) = (1.0f64, 0.0f64);
    for n in 0..=12 {
        let w = rewrite("L", &[('L', "L+R+"), ('R', "-L-R")], n);
        let d = t.interpret(&Word::from_symbols(&w)).unwrap();
        assert_eq!(d.segments().len(), 1 << n);
        assert_eq!(d.end_state().position, DVec2::new(re, im), "n = {n}");
        let mut edges: Vec<[i64; 4]> = d
            .segments()
            .iter()
            .map(|s| {
                let (a, b) = (s.start.round(), s.end.round());
                let (a, b) = if (a.x, a.y) < (b.x, b.y) {
                    (a, b)
                } else {
                    (b, a)
                };
                [a.x as i64, a.y as i64, b.x as i64, b.y as i64]
            })
            .collect();
        edges.sort_unstable();
        edges.dedup();
        assert_eq!(edges.len(), 1 << n);
        (re, im) = (re - im, re + im);
    }
    // `F` is just a variable for this turtle.
    assert!(
        t.interpret(&Word::from_symbols("FFF"))
            .unwrap()
            .segments()
            .is_empty()
    );
}

#[test]
fn regular_polygons_close() {
    assert_eq!(draw(90.0, "F+F+F+F").end_state().position, DVec2::ZERO);
    assert_eq!(draw(90.0, "F-F-F-F").end_state().position, DVec2::ZERO);
    let tri = draw(60.0, "F++F++F");
    assert!(close(tri.end_state().position, DVec2::ZERO, 1e-15));
    let hept = draw(360.0 / 7.0, "F+F+F+F+F+F+F+");
    assert!(close(hept.end_state().position, DVec2::ZERO, 1e-14));
    // After a full turn the heading is back (up to rounding).
    assert!(close(hept.end_state().heading, DVec2::X, 1e-14));
}

#[test]
fn square_corners_are_where_geometry_puts_them() {
    let d = draw(90.0, "F+F+F+F");
    let ends: Vec<DVec2> = d.segments().iter().map(|s| s.end).collect();
    assert_eq!(
        ends,
        [
            DVec2::new(1.0, 0.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(0.0, 1.0),
            DVec2::ZERO
        ]
    );
    // Heading 90° starts upward; `-` then turns clockwise, to +x.
    let t = Turtle2::new(TurtleSettings2 {
        heading: 90.0,
        step: 2.0,
        position: DVec2::new(1.0, 1.0),
        ..TurtleSettings2::default()
    })
    .unwrap();
    let d = t.interpret(&Word::from_symbols("F-F")).unwrap();
    assert_eq!(d.segments()[0].end, DVec2::new(1.0, 3.0));
    assert_eq!(d.end_state().position, DVec2::new(3.0, 3.0));
}

/// A random balanced word over the 2D commands.
fn random_word(rng: &mut Pcg64Mcg, len: usize) -> String {
    let mut s = String::new();
    let mut open = 0;
    for _ in 0..len {
        match rng.random_range(0..9) {
            0..=2 => s.push('F'),
            3 => s.push('f'),
            4 => s.push('+'),
            5 => s.push('-'),
            6 => s.push('|'),
            7 => {
                s.push('[');
                open += 1;
            }
            _ if open > 0 => {
                s.push(']');
                open -= 1;
            }
            _ => s.push('!'),
        }
    }
    s.extend(std::iter::repeat_n(']', open));
    s
}

#[test]
fn push_and_pop_restore_position_heading_width_and_colour() {
    let mut rng = Pcg64Mcg::seed_from_u64(7);
    let t = turtle(25.7);
    for _ in 0..200 {
        let (a, b, c) = (
            random_word(&mut rng, 30),
            random_word(&mut rng, 40),
            random_word(&mut rng, 20),
        );
        let with = t
            .interpret(&Word::from_symbols(&format!("{a}[{b}!']{c}")))
            .unwrap();
        let without = t
            .interpret(&Word::from_symbols(&format!("{a}{c}")))
            .unwrap();
        assert_eq!(with.end_state(), without.end_state());
    }
}

#[test]
fn turn_around_reverses() {
    let d = draw(33.0, "F+F|F-F");
    assert!(close(d.end_state().position, DVec2::ZERO, 1e-15));
    let d = draw(90.0, "|");
    assert_eq!(d.end_state().heading, DVec2::NEG_X);
    // `|` is a half turn: the same as +(180).
    let w = modules(&[('F', &[]), ('+', &[180.0]), ('F', &[])]);
    let d = turtle(90.0).interpret(&w).unwrap();
    assert_eq!(d.end_state().position.x, 0.0);
}

#[test]
fn segments_carry_their_bracket_depth() {
    let d = draw(30.0, "F[+F[-F]F]F");
    let depths: Vec<u32> = d.segments().iter().map(|s| s.depth).collect();
    assert_eq!(depths, [0, 1, 2, 1, 0]);
}

#[test]
fn polylines_break_at_moves_and_brackets_but_not_at_turns() {
    let lines = |w: &str| draw(90.0, w).polylines();
    assert_eq!(lines("F+F-F").len(), 1);
    assert_eq!(lines("F+F-F")[0].points.len(), 4);
    let l = lines("FFfFF");
    assert_eq!(l.len(), 2);
    assert_eq!(l[0].points, [DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)]);
    assert_eq!(l[1].points[0], DVec2::new(3.0, 0.0));
    // `[` starts a polyline (depth 1), `]` jumps back, so F[F]F is three.
    let l = lines("F[+F]F");
    assert_eq!(l.len(), 3);
    assert_eq!(l.iter().map(|p| p.depth).collect::<Vec<_>>(), [0, 1, 0]);
    // Even an empty branch breaks the run.
    assert_eq!(lines("F[]F").len(), 2);
    // A width or colour change breaks it too (one stroke per polyline).
    assert_eq!(lines("F!F'F").len(), 3);
    // Every segment is in exactly one polyline.
    let d = draw(25.0, &rewrite("X", &PLANT_1_24D, 4));
    let total: usize = d.polylines().iter().map(|p| p.points.len() - 1).sum();
    assert_eq!(total, d.segments().len());
}

#[test]
fn parametric_modules_override_the_defaults() {
    let w = modules(&[
        ('F', &[2.5]),
        ('+', &[30.0]),
        ('f', &[2.0]),
        ('-', &[120.0]),
        ('!', &[0.25]),
        ('\'', &[3.0]),
        ('F', &[1.0, 99.0]), // extra parameters are ignored
        ('X', &[f64::NAN]),  // a grammar variable: its parameters are not looked at
    ]);
    let d = turtle(90.0).interpret(&w).unwrap();
    let (s30, c30) = 30f64.to_radians().sin_cos();
    // 2.5 along +x, then 2 at 30°, then the heading is 30° - 120° = -90°.
    let p = DVec2::new(2.5 + 2.0 * c30, 2.0 * s30);
    let s = d.segments();
    assert_eq!(s.len(), 2);
    assert_eq!(s[0].end, DVec2::new(2.5, 0.0));
    assert!(close(s[1].start, p, 1e-14));
    assert!(close(s[1].end, p + DVec2::new(0.0, -1.0), 1e-14));
    assert_eq!((s[1].width, s[1].colour), (0.25, 3));
    assert_eq!((s[0].width, s[0].colour), (1.0, 0));
}

#[test]
fn thinner_and_colour_without_parameters() {
    let d = draw(90.0, "F!F!F''F");
    let w: Vec<f64> = d.segments().iter().map(|s| s.width).collect();
    assert_eq!(w, [1.0, 0.7, 0.7 * 0.7, 0.7 * 0.7]);
    let c: Vec<u16> = d.segments().iter().map(|s| s.colour).collect();
    assert_eq!(c, [0, 0, 0, 2]);
}

#[test]
fn polygons_record_vertices_and_close() {
    // A unit square from f moves and `.` marks: the repeated and closing vertices fold.
    let d = draw(90.0, "{.f.+f.+f.+f.}");
    assert!(d.segments().is_empty());
    let p = &d.polygons()[0];
    assert_eq!(p.vertices, [DVec2::ZERO, DVec2::X, DVec2::ONE, DVec2::Y]);
    // Shoelace area of the recorded polygon: 1.
    let n = p.vertices.len();
    let area: f64 = (0..n)
        .map(|i| p.vertices[i].perp_dot(p.vertices[(i + 1) % n]))
        .sum::<f64>()
        / 2.0;
    assert_eq!(area, 1.0);
    // F inside a polygon draws and records; a two-vertex "polygon" is dropped; nesting works.
    let d = draw(90.0, "[{F+F+F}]{f}{.f{.f+f+f}}");
    assert_eq!(d.segments().len(), 3);
    assert_eq!(d.polygons().len(), 2);
    assert_eq!(d.polygons()[0].vertices.len(), 3);
    // ABOP's leaf, Fig. 5.5 style: a hexagon-like outline from f moves.
    let d = draw(22.5, "{.-f.+f.+f.-|-f.+f.+f.}");
    assert_eq!(d.polygons()[0].vertices.len(), 6);
}

#[test]
fn streaming_equals_whole_word_interpretation() {
    let mut rng = Pcg64Mcg::seed_from_u64(11);
    let t = turtle(17.0);
    for _ in 0..50 {
        let s = random_word(&mut rng, 500);
        let lengths: Vec<[f64; 1]> = s.chars().map(|_| [rng.random_range(0.1..3.0)]).collect();
        let ms: Vec<(char, &[f64])> = s
            .chars()
            .zip(&lengths)
            .enumerate()
            .map(|(i, (c, l))| {
                (
                    c,
                    if c == 'F' && i % 3 == 0 {
                        &l[..]
                    } else {
                        &[][..]
                    },
                )
            })
            .collect();
        let w = modules(&ms);
        let whole = t.interpret(&w).unwrap();
        let streamed = t.interpret_modules(w.iter()).unwrap();
        assert_eq!(whole, streamed);
        let mut it = t.interpreter();
        for m in &w {
            it.feed(m).unwrap();
        }
        assert_eq!(it.modules_fed(), w.len());
        assert_eq!(it.finish().unwrap(), whole);
    }
}

#[test]
fn unbalanced_brackets_are_errors_at_their_index() {
    let t = turtle(90.0);
    let err = |w: &str| t.interpret(&Word::from_symbols(w)).unwrap_err();
    assert_eq!(
        err("F]F"),
        Error::Unbalanced {
            symbol: ']',
            index: 1
        }
    );
    assert_eq!(
        err("F[F]]"),
        Error::Unbalanced {
            symbol: ']',
            index: 4
        }
    );
    assert_eq!(
        err("FF[F[F]"),
        Error::Unbalanced {
            symbol: '[',
            index: 2
        }
    );
    assert_eq!(
        err("F}"),
        Error::Unbalanced {
            symbol: '}',
            index: 1
        }
    );
    assert_eq!(
        err("F{.f.f"),
        Error::Unbalanced {
            symbol: '{',
            index: 1
        }
    );
    // The earliest unclosed one is reported.
    assert_eq!(
        err("{[F"),
        Error::Unbalanced {
            symbol: '{',
            index: 0
        }
    );
    // The incremental interpreter reports at the module's stream index and stays failed.
    let mut it = t.interpreter();
    it.feed(Module {
        symbol: 'F',
        params: &[],
    })
    .unwrap();
    let e = it
        .feed(Module {
            symbol: ']',
            params: &[],
        })
        .unwrap_err();
    assert_eq!(
        e,
        Error::Unbalanced {
            symbol: ']',
            index: 1
        }
    );
    assert_eq!(
        it.feed(Module {
            symbol: 'F',
            params: &[]
        }),
        Err(e.clone())
    );
    assert_eq!(it.finish(), Err(e));
}

#[test]
fn bad_settings_are_refused() {
    let bad = |s: TurtleSettings2| Turtle2::new(s).unwrap_err();
    let d = TurtleSettings2::default;
    assert!(matches!(
        bad(TurtleSettings2 {
            step: f64::NAN,
            ..d()
        }),
        Error::NonFinite { name: "step", .. }
    ));
    assert!(matches!(
        bad(TurtleSettings2 { step: 0.0, ..d() }),
        Error::OutOfRange { name: "step", .. }
    ));
    assert!(matches!(
        bad(TurtleSettings2 {
            angle: f64::INFINITY,
            ..d()
        }),
        Error::NonFinite { name: "angle", .. }
    ));
    assert!(matches!(
        bad(TurtleSettings2 {
            heading: f64::NAN,
            ..d()
        }),
        Error::NonFinite {
            name: "heading",
            ..
        }
    ));
    assert!(matches!(
        bad(TurtleSettings2 {
            position: DVec2::new(0.0, f64::NEG_INFINITY),
            ..d()
        }),
        Error::NonFinite {
            name: "position.y",
            ..
        }
    ));
    assert!(matches!(
        bad(TurtleSettings2 { width: -1.0, ..d() }),
        Error::OutOfRange { name: "width", .. }
    ));
    assert!(matches!(
        bad(TurtleSettings2 {
            width: f64::NAN,
            ..d()
        }),
        Error::NonFinite { name: "width", .. }
    ));
    assert!(matches!(
        bad(TurtleSettings2 {
            width_factor: 1.5,
            ..d()
        }),
        Error::OutOfRange {
            name: "width_factor",
            ..
        }
    ));
    let limits = TurtleLimits {
        segments: fractal_lsys::MAX_SEGMENTS + 1,
        ..TurtleLimits::default()
    };
    assert!(matches!(
        bad(TurtleSettings2 { limits, ..d() }),
        Error::OutOfRange {
            name: "limits.segments",
            ..
        }
    ));
    let limits = TurtleLimits {
        depth: fractal_lsys::MAX_DEPTH + 1,
        ..TurtleLimits::default()
    };
    assert!(matches!(
        bad(TurtleSettings2 { limits, ..d() }),
        Error::OutOfRange {
            name: "limits.depth",
            ..
        }
    ));
}

#[test]
fn bad_module_parameters_are_errors_with_the_index() {
    let t = turtle(90.0);
    let run = |symbol: char, value: f64| {
        let w = modules(&[('F', &[]), ('F', &[]), (symbol, &[value])]);
        t.interpret(&w).unwrap_err()
    };
    for (symbol, value) in [
        ('F', f64::NAN),
        ('f', f64::INFINITY),
        ('+', f64::NAN),
        ('-', f64::NEG_INFINITY),
        ('!', -0.5),
        ('!', f64::NAN),
        ('\'', -1.0),
        ('\'', 70000.0),
    ] {
        match run(symbol, value) {
            Error::InvalidParameter {
                index, symbol: s, ..
            } => assert_eq!((index, s), (2, symbol)),
            e => panic!("{symbol}({value}): {e:?}"),
        }
    }
    // Finite lengths that overflow the position.
    let w = modules(&[('F', &[1e308]), ('F', &[1e308])]);
    assert!(matches!(
        t.interpret(&w),
        Err(Error::InvalidParameter {
            index: 1,
            symbol: 'F',
            ..
        })
    ));
}

#[test]
fn output_limits_are_checked_before_allocating() {
    let small = |limits: TurtleLimits| {
        Turtle2::new(TurtleSettings2 {
            limits,
            ..TurtleSettings2::default()
        })
        .unwrap()
    };
    let l = TurtleLimits::default;
    let t = small(TurtleLimits {
        segments: 10,
        ..l()
    });
    assert!(t.interpret(&Word::from_symbols(&"F".repeat(10))).is_ok());
    assert_eq!(
        t.interpret(&Word::from_symbols(&"F+".repeat(11))),
        Err(Error::LimitExceeded {
            what: "segments",
            limit: 10,
            requested: 11
        })
    );
    // The streaming form stops at the eleventh segment.
    let w = Word::from_symbols(&"F".repeat(11));
    assert!(matches!(
        t.interpret_modules(w.iter()),
        Err(Error::LimitExceeded {
            what: "segments",
            limit: 10,
            requested: 11
        })
    ));
    let t = small(TurtleLimits { depth: 3, ..l() });
    assert!(t.interpret(&Word::from_symbols("[[[F]]]")).is_ok());
    assert!(matches!(
        t.interpret(&Word::from_symbols("[[[[F]]]]")),
        Err(Error::LimitExceeded {
            what: "bracket depth",
            limit: 3,
            ..
        })
    ));
    assert!(matches!(
        t.interpret(&Word::from_symbols("{{{{}}}}")),
        Err(Error::LimitExceeded {
            what: "polygon nesting",
            limit: 3,
            ..
        })
    ));
    // The budget counts vertices as they are recorded: the square's closing repeat of its
    // first vertex is the fifth, dropped only at `}`.
    let t = small(TurtleLimits {
        polygon_vertices: 5,
        ..l()
    });
    assert!(t.interpret(&Word::from_symbols("{.f.+f.+f.+f.}")).is_ok());
    assert!(matches!(
        t.interpret(&Word::from_symbols("{.f.+f.+f.+f.}{.f.+f.f}")),
        Err(Error::LimitExceeded {
            what: "polygon vertices",
            limit: 5,
            requested: 6
        })
    ));
}

#[test]
fn svg_has_one_polyline_per_chain_and_a_fitted_flipped_view_box() {
    let d = draw(90.0, "F+F+F+F");
    let mut out = Vec::new();
    d.write_svg(&mut out, &SvgStyle::default()).unwrap();
    let svg = String::from_utf8(out).unwrap();
    assert!(svg.starts_with("<?xml"));
    assert_eq!(svg.matches("<svg ").count(), 1);
    assert!(svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<polyline ").count(), 1);
    // Bounds [0,1]², margin 5% of 1 plus half the stroke (1): 0.55 on every side; y flipped.
    assert!(svg.contains("viewBox=\"-0.55 -1.55 2.1 2.1\""), "{svg}");
    assert!(svg.contains("points=\"0,0 1,0 1,-1 0,-1 0,0\""), "{svg}");
    assert!(svg.contains("stroke=\"#6b4423\" stroke-width=\"1\""));
    // Every element is closed: one `/>` per polyline/polygon, one `</g>`.
    let d = draw(25.0, &rewrite("X", &PLANT_1_24D, 3));
    let mut out = Vec::new();
    let style = SvgStyle {
        background: Some([255, 255, 255]),
        ..SvgStyle::default()
    };
    d.write_svg(&mut out, &style).unwrap();
    let svg = String::from_utf8(out).unwrap();
    assert_eq!(svg.matches("<polyline ").count(), d.polylines().len());
    assert_eq!(svg.matches("/>").count(), d.polylines().len() + 1);
    assert_eq!(svg.matches('<').count(), svg.matches('>').count());
    // Limited precision.
    let t = Turtle2::new(TurtleSettings2 {
        step: 1.0 / 3.0,
        ..TurtleSettings2::default()
    })
    .unwrap();
    let d = t.interpret(&Word::from_symbols("{.F+F+F}")).unwrap();
    let mut out = Vec::new();
    let style = SvgStyle {
        palette: TurtlePalette::new(vec![[1, 2, 3]]).unwrap(),
        ..SvgStyle::default()
    };
    d.write_svg(&mut out, &style).unwrap();
    let svg = String::from_utf8(out).unwrap();
    assert!(svg.contains("0.333,0 0.333,-0.333"), "{svg}");
    assert_eq!(svg.matches("<polygon ").count(), 1);
    assert!(svg.contains("fill=\"#010203\""));
}

#[test]
fn svg_of_an_empty_or_degenerate_drawing_is_valid() {
    let mut out = Vec::new();
    draw(90.0, "")
        .write_svg(&mut out, &SvgStyle::default())
        .unwrap();
    assert!(
        String::from_utf8(out)
            .unwrap()
            .contains("viewBox=\"0 0 1 1\"")
    );
    // A horizontal line with no margin still gets a non-empty view box.
    let mut out = Vec::new();
    let style = SvgStyle {
        margin: 0.0,
        stroke_scale: 0.0,
        ..SvgStyle::default()
    };
    draw(90.0, "FF").write_svg(&mut out, &style).unwrap();
    assert!(
        String::from_utf8(out)
            .unwrap()
            .contains("viewBox=\"0 -1 2 2\"")
    );
}

#[test]
fn bad_svg_styles_and_io_errors_are_reported() {
    let d = draw(90.0, "F");
    let mut out = Vec::new();
    for style in [
        SvgStyle {
            stroke_scale: -1.0,
            ..SvgStyle::default()
        },
        SvgStyle {
            margin: f64::NAN,
            ..SvgStyle::default()
        },
        SvgStyle {
            size: 0.0,
            ..SvgStyle::default()
        },
        SvgStyle {
            precision: 13,
            ..SvgStyle::default()
        },
    ] {
        assert!(matches!(
            d.write_svg(&mut out, &style),
            Err(Error::OutOfRange { .. } | Error::NonFinite { .. })
        ));
    }
    assert!(matches!(
        d.write_svg(&mut Broken, &SvgStyle::default()),
        Err(Error::Io(m)) if m.contains("disk full")
    ));
    assert!(TurtlePalette::new(Vec::new()).is_err());
}

#[test]
fn the_segment_constant_is_enforced_before_allocating() {
    // 2^25 + 1 draws: refused by the counting pass, before 1.6 GB of segments is reserved.
    let n = fractal_lsys::MAX_SEGMENTS + 1;
    let w = Word::from_parts(vec!['F'; n], Vec::new(), Vec::new()).unwrap();
    assert_eq!(
        turtle(90.0).interpret(&w),
        Err(Error::LimitExceeded {
            what: "segments",
            limit: fractal_lsys::MAX_SEGMENTS as u64,
            requested: n as u64
        })
    );
}

#[test]
fn a_million_turns_do_not_drift() {
    // 10^6 turns by 0.7°: the heading stays a unit vector and points at 700000° = 160° (mod
    // 360), up to the rounding of a million products.
    let d = draw(0.7, &"+".repeat(1_000_000));
    let h = d.end_state().heading;
    assert!((h.length() - 1.0).abs() < 1e-15);
    let (s, c) = 160f64.to_radians().sin_cos();
    assert!(close(h, DVec2::new(c, s), 1e-9), "{h}");
}
