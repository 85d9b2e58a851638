//! The examples of ABOP chapter 1 (Prusinkiewicz & Lindenmayer, The Algorithmic Beauty of
//! Plants, 1990) and the monopodial tree of chapter 2, with the productions exactly as
//! printed, checked against oracles that do not use the crate's derivation code: symbol
//! counts from the linear recurrence `c_{k+1} = c_k · M` over the production counts, closed
//! forms of those counts, bracket depths from the structure of the productions, and short
//! words written out by hand.

use std::collections::BTreeMap;

use fractal_lsys::{LSystem, Limits, Word};

/// Symbol counts after `n` steps of a D0L system by the linear recurrence over symbol
/// counts: each symbol `s` with a production contributes its count to every symbol of its
/// successor, a symbol without one keeps its count. Independent of the crate.
fn recurrence(axiom: &str, productions: &[(char, &str)], n: u32) -> BTreeMap<char, u128> {
    let mut counts: BTreeMap<char, u128> = BTreeMap::new();
    for c in axiom.chars() {
        *counts.entry(c).or_default() += 1;
    }
    for _ in 0..n {
        let mut next: BTreeMap<char, u128> = BTreeMap::new();
        for (&s, &k) in &counts {
            match productions.iter().find(|(p, _)| *p == s) {
                Some((_, successor)) => {
                    for t in successor.chars() {
                        *next.entry(t).or_default() += k;
                    }
                }
                None => *next.entry(s).or_default() += k,
            }
        }
        counts = next;
    }
    counts
}

fn counts_of(word: &Word) -> BTreeMap<char, u128> {
    let mut counts: BTreeMap<char, u128> = BTreeMap::new();
    for c in word.chars() {
        *counts.entry(c).or_default() += 1;
    }
    counts
}

fn max_bracket_depth(word: &Word) -> usize {
    let (mut depth, mut max) = (0usize, 0usize);
    for c in word.chars() {
        match c {
            '[' => {
                depth += 1;
                max = max.max(depth);
            }
            ']' => depth = depth.checked_sub(1).expect("balanced brackets"),
            _ => {}
        }
    }
    assert_eq!(depth, 0, "balanced brackets");
    max
}

/// A D0L grammar text from the parts of a figure caption.
fn d0l_text(n: u32, angle: f64, axiom: &str, productions: &[(char, &str)]) -> String {
    let mut text = format!("n: {n}\nangle: {angle}\naxiom: {axiom}\n");
    for (p, s) in productions {
        text.push_str(&format!("{p} -> {s}\n"));
    }
    text
}

fn derive(text: &str, n: u32) -> Word {
    LSystem::parse(text)
        .expect("grammar parses")
        .derive(n)
        .expect("derives")
}

#[test]
fn algae_lengths_are_fibonacci_numbers() {
    // ABOP §1.2: Lindenmayer's model of Anabaena catenula.
    let sys = LSystem::parse("axiom: A\np1: A -> AB\np2: B -> A").unwrap();
    let by_hand = ["A", "AB", "ABA", "ABAAB", "ABAABABA", "ABAABABAABAAB"];
    for (n, w) in by_hand.iter().enumerate() {
        assert_eq!(sys.derive(n as u32).unwrap().to_string(), *w);
    }
    let (mut a, mut b) = (1u64, 1u64); // F(1), F(2)
    for n in 0..30 {
        // |word n| = F(n + 2).
        let len = sys.derive(n).unwrap().len() as u64;
        assert_eq!(len, b, "n = {n}");
        (a, b) = (b, a + b);
    }
}

#[test]
fn koch_curves_of_figure_1_9() {
    // (caption, n, successor of F, segments as a closed form)
    let figures: [(&str, u32, &str, u128); 6] = [
        ("1.9a", 4, "FF-F-F-F-F-F+F", 4 * 8u128.pow(4)),
        ("1.9b", 4, "FF-F-F-F-FF", 4 * 7u128.pow(4)),
        ("1.9c", 3, "FF-F+F-F-FF", 4 * 7u128.pow(3)),
        ("1.9d", 4, "FF-F--F-F", 4 * 5u128.pow(4)),
        ("1.9e", 5, "F-FF--F-F", 4 * 5u128.pow(5)),
        ("1.9f", 4, "F-F+F-F-F", 4 * 5u128.pow(4)),
    ];
    for (figure, n, successor, segments) in figures {
        let productions = [('F', successor)];
        let text = d0l_text(n, 90.0, "F-F-F-F", &productions);
        let sys = LSystem::parse(&text).unwrap();
        assert!(sys.kind().is_d0l(), "{figure}");
        assert_eq!(sys.iterations(), Some(n));
        assert_eq!(sys.angle(), 90.0);
        // One step by hand: every F of the axiom replaced by the successor.
        assert_eq!(
            sys.derive(1).unwrap().to_string(),
            [successor; 4].join("-"),
            "{figure}"
        );
        let word = sys.derive(n).unwrap();
        let counts = counts_of(&word);
        assert_eq!(counts, recurrence("F-F-F-F", &productions, n), "{figure}");
        assert_eq!(counts[&'F'], segments, "{figure}");
    }
}

#[test]
fn dragon_curve_of_figure_1_10a() {
    // F_l and F_r are written L and R.
    let productions = [('L', "L+R+"), ('R', "-L-R")];
    let text = format!("{}draw: L R\n", d0l_text(10, 90.0, "L", &productions));
    let sys = LSystem::parse(&text).unwrap();
    assert_eq!(sys.draw_symbols(), &['L', 'R']);
    let by_hand = ["L", "L+R+", "L+R++-L-R+", "L+R++-L-R++-L+R+--L-R+"];
    for (n, w) in by_hand.iter().enumerate() {
        assert_eq!(sys.derive(n as u32).unwrap().to_string(), *w);
    }
    let word = sys.derive(10).unwrap();
    let counts = counts_of(&word);
    assert_eq!(counts, recurrence("L", &productions, 10));
    // Every segment becomes two: 2^10 segments.
    assert_eq!(counts[&'L'] + counts[&'R'], 1 << 10);
}

#[test]
fn sierpinski_gasket_of_figure_1_10b() {
    let productions = [('L', "R+L+R"), ('R', "L-R-L")];
    let sys = LSystem::parse(&d0l_text(6, 60.0, "R", &productions)).unwrap();
    assert_eq!(sys.angle(), 60.0);
    assert_eq!(sys.derive(1).unwrap().to_string(), "L-R-L");
    assert_eq!(sys.derive(2).unwrap().to_string(), "R+L+R-L-R-L-R+L+R");
    let word = sys.derive(6).unwrap();
    let counts = counts_of(&word);
    assert_eq!(counts, recurrence("R", &productions, 6));
    // Every segment becomes three: 3^6 segments.
    assert_eq!(counts[&'L'] + counts[&'R'], 729);
}

#[test]
fn plants_of_figure_1_24() {
    // (caption, n, δ, ω, productions, F count in closed form, bracket depth)
    type Figure = (
        &'static str,
        u32,
        f64,
        &'static str,
        &'static [(char, &'static str)],
        u128,
        usize,
    );
    let figures: [Figure; 6] = [
        (
            "1.24a",
            5,
            25.7,
            "F",
            &[('F', "F[+F]F[-F]F")],
            5u128.pow(5),
            5,
        ),
        (
            "1.24b",
            5,
            20.0,
            "F",
            &[('F', "F[+F]F[-F][F]")],
            5u128.pow(5),
            5,
        ),
        (
            "1.24c",
            4,
            22.5,
            "F",
            &[('F', "FF-[-F+F+F]+[+F-F-F]")],
            8u128.pow(4),
            4,
        ),
        // X_n = 3^n, F_{k+1} = 2 F_k + 2 X_k, so F_n = 2 (3^n - 2^n).
        (
            "1.24d",
            7,
            20.0,
            "X",
            &[('X', "F[+X]F[-X]+X"), ('F', "FF")],
            2 * (3u128.pow(7) - 2u128.pow(7)),
            7,
        ),
        (
            "1.24e",
            7,
            25.7,
            "X",
            &[('X', "F[+X][-X]FX"), ('F', "FF")],
            2 * (3u128.pow(7) - 2u128.pow(7)),
            7,
        ),
        // X_n = 4^n, F_{k+1} = 2 F_k + 2 X_k, so F_n = 2^n (2^n - 1); X sits two
        // brackets deeper each step.
        (
            "1.24f",
            5,
            22.5,
            "X",
            &[('X', "F-[[X]+X]+F[+X]-X"), ('F', "FF")],
            2u128.pow(5) * (2u128.pow(5) - 1),
            10,
        ),
    ];
    for (figure, n, delta, axiom, productions, f_count, depth) in figures {
        let sys = LSystem::parse(&d0l_text(n, delta, axiom, productions)).unwrap();
        assert!(sys.kind().is_d0l() && sys.kind().bracketed, "{figure}");
        assert_eq!(sys.angle(), delta);
        assert_eq!(sys.derive(1).unwrap().to_string(), productions[0].1);
        let word = sys.derive(n).unwrap();
        let counts = counts_of(&word);
        assert_eq!(counts, recurrence(axiom, productions, n), "{figure}");
        assert_eq!(counts[&'F'], f_count, "{figure}");
        assert_eq!(max_bracket_depth(&word), depth, "{figure}");
    }
    // Two steps of 1.24a, written out by hand.
    let a = derive(&d0l_text(5, 25.7, "F", &[('F', "F[+F]F[-F]F")]), 2);
    assert_eq!(
        a.to_string(),
        "F[+F]F[-F]F[+F[+F]F[-F]F]F[+F]F[-F]F[-F[+F]F[-F]F]F[+F]F[-F]F"
    );
}

#[test]
fn signal_propagation_on_page_30() {
    // b < a -> b, b -> a: the signal b moves one cell to the right each step.
    let sys = LSystem::parse("axiom: baaaaaaaa\np1: b < a -> b\np2: b -> a").unwrap();
    assert!(sys.kind().context_sensitive);
    for n in 0..9 {
        let expected = format!("{}b{}", "a".repeat(n), "a".repeat(8 - n));
        assert_eq!(sys.derive(n as u32).unwrap().to_string(), expected);
    }
    assert_eq!(sys.derive(9).unwrap().to_string(), "aaaaaaaaa");
}

#[test]
fn parametric_derivation_of_section_1_10_1() {
    let text = "ω: B(2)A(4,4)
p1: A(x,y) : y <= 3 → A(x*2,x+y)
p2: A(x,y) : y > 3 → B(x)A(x/y,0)
p3: B(x) : x < 1 → C
p4: B(x) : x >= 1 → B(x-1)";
    let sys = LSystem::parse(text).unwrap();
    // The words listed in the book, checked against the rules by hand:
    // A(4,4): y > 3 gives B(4)A(1,0); A(1,0): y <= 3 gives A(2,1); then A(4,3), A(8,7);
    // A(8,7): y > 3 gives B(8)A(8/7,0). B(x) counts down to B(0), which becomes C.
    let words = [
        "B(2)A(4,4)",
        "B(1)B(4)A(1,0)",
        "B(0)B(3)A(2,1)",
        "CB(2)A(4,3)",
        "CB(1)A(8,7)",
    ];
    for (n, w) in words.iter().enumerate() {
        assert_eq!(sys.derive(n as u32).unwrap().to_string(), *w);
    }
    let w5 = sys.derive(5).unwrap();
    let symbols: String = w5.symbols().iter().collect();
    assert_eq!(symbols, "CBBA");
    assert_eq!(w5.params(1), &[0.0]);
    assert_eq!(w5.params(2), &[8.0]);
    assert_eq!(w5.params(3), &[8.0 / 7.0, 0.0]);
    assert_eq!(w5.params(3)[0].to_string(), "1.1428571428571428");
}

#[test]
fn stochastic_plant_of_figure_1_27_draws_with_the_published_probabilities() {
    // 10 000 F's rewritten once: p1 F[+F]F[-F]F (.33) adds one + and one -, p2 F[+F]F
    // (.33) one +, p3 F[-F]F (.34) one -. So n1 + n2 = #+, n1 + n3 = #-, n1 + n2 + n3 = N.
    let n = 10_000u32;
    let text = format!(
        "axiom: {}\np1: F (0.33) -> F[+F]F[-F]F\np2: F (0.33) -> F[+F]F\np3: F (0.34) -> F[-F]F",
        "F".repeat(n as usize)
    );
    let sys = LSystem::parse(&text).unwrap();
    assert!(sys.kind().stochastic);
    for seed in [0u64, 1, 2, 12345] {
        let word = sys.clone().with_seed(seed).derive(1).unwrap();
        let plus = word.chars().filter(|&c| c == '+').count() as f64;
        let minus = word.chars().filter(|&c| c == '-').count() as f64;
        let total = f64::from(n);
        let n1 = plus + minus - total;
        let n2 = total - minus;
        let n3 = total - plus;
        for (count, p) in [(n1, 0.33), (n2, 0.33), (n3, 0.34)] {
            // Binomial: within 5 standard deviations.
            let sd = (total * p * (1.0 - p)).sqrt();
            assert!(
                (count - total * p).abs() < 5.0 * sd,
                "seed {seed}: {count} draws for p = {p}"
            );
        }
    }
}

#[test]
fn monopodial_tree_of_figure_2_6() {
    let text = "#define r1 0.9
#define r2 0.6
#define a0 45
#define a2 45
#define d 137.5
#define wr 0.707
ω: A(1,10)
p1: A(l,w) : * → !(w)F(l)[&(a0)B(l*r2,w*wr)]/(d)A(l*r1,w*wr)
p2: B(l,w) : * → !(w)F(l)[-(a2)$C(l*r2,w*wr)]C(l*r1,w*wr)
p3: C(l,w) : * → !(w)F(l)[+(a2)$B(l*r2,w*wr)]B(l*r1,w*wr)";
    let sys = LSystem::parse(text).unwrap();
    assert!(sys.kind().parametric && sys.kind().bracketed);
    assert_eq!(sys.constant("d"), Some(137.5));
    let n = 10;
    let word = sys.derive(n).unwrap();
    // Counts: the parameters do not change which production applies.
    let shape = [('A', "!F[&B]/A"), ('B', "!F[-$C]C"), ('C', "!F[+$B]B")];
    assert_eq!(counts_of(&word), recurrence("A", &shape, n));
    // The trunk (the modules outside every branch): F(1), F(r1), F(r1²), ... and widths
    // !(10), !(10 wr), ..., ending with A(r1^n, 10 wr^n).
    let mut depth = 0;
    let mut trunk_f = Vec::new();
    let mut trunk_w = Vec::new();
    let mut apex = None;
    for m in word.iter() {
        match m.symbol {
            '[' => depth += 1,
            ']' => depth -= 1,
            'F' if depth == 0 => trunk_f.push(m.params[0]),
            '!' if depth == 0 => trunk_w.push(m.params[0]),
            'A' => apex = Some(m.params.to_vec()),
            _ => {}
        }
    }
    assert_eq!(trunk_f.len(), n as usize);
    for (k, (&l, &w)) in trunk_f.iter().zip(&trunk_w).enumerate() {
        let k = k as i32;
        assert!((l - 0.9f64.powi(k)).abs() < 1e-12, "F({l}) at {k}");
        assert!((w - 10.0 * 0.707f64.powi(k)).abs() < 1e-12, "!({w}) at {k}");
    }
    let apex = apex.expect("the apex A");
    assert!((apex[0] - 0.9f64.powi(10)).abs() < 1e-12);
    assert!((apex[1] - 10.0 * 0.707f64.powi(10)).abs() < 1e-12);
    // Branch angles are the constants.
    let amp = word.iter().find(|m| m.symbol == '&').expect("a branch");
    assert_eq!(amp.params, &[45.0]);
}

#[test]
fn bush_of_figure_1_25() {
    let text = "n: 7
angle: 22.5
ω: A
p1: A → [&FL!A]/////’[&FL!A]///////’[&FL!A]
p2: F → S ///// F
p3: S → F L
p4: L → [’’’∧∧{-f+f+f-|-f+f+f}]";
    let sys = LSystem::parse(text).unwrap();
    assert!(sys.kind().is_d0l());
    // Typographic characters read as ASCII; whitespace in successors ignored.
    let shape = [
        ('A', "[&FL!A]/////'[&FL!A]///////'[&FL!A]"),
        ('F', "S/////F"),
        ('S', "FL"),
        ('L', "['''^^{-f+f+f-|-f+f+f}]"),
    ];
    assert_eq!(sys.derive(1).unwrap().to_string(), shape[0].1);
    let word = sys.derive(7).unwrap();
    assert_eq!(counts_of(&word), recurrence("A", &shape, 7));
}

/// Every grammar file the examples ship (`examples/grammars/` in the workspace) parses and
/// derives its `n` steps within the default limits; the ABOP files give the published counts.
#[test]
fn grammar_files_parse_and_derive() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/grammars");
    let mut names = Vec::new();
    for entry in std::fs::read_dir(&dir).expect("grammars directory") {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("lsys") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let sys = LSystem::parse(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let n = sys.iterations().expect("every file gives n");
        let word = sys
            .derive_with(n, &Limits::default())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!word.is_empty());
        let name = path.file_stem().unwrap().to_str().unwrap().to_owned();
        let counts = counts_of(&word);
        let segments: u128 = sys
            .draw_symbols()
            .iter()
            .map(|c| counts.get(c).copied().unwrap_or(0))
            .sum();
        let expected: Option<u128> = match name.as_str() {
            "koch-1.9a" => Some(4 * 8u128.pow(4)),
            "koch-1.9b" => Some(4 * 7u128.pow(4)),
            "koch-1.9c" => Some(4 * 7u128.pow(3)),
            "koch-1.9d" | "koch-1.9f" => Some(4 * 5u128.pow(4)),
            "koch-1.9e" => Some(4 * 5u128.pow(5)),
            "dragon" => Some(1 << 10),
            "sierpinski-gasket" => Some(729),
            "plant-1.24a" | "plant-1.24b" => Some(3125),
            "plant-1.24c" => Some(4096),
            "plant-1.24d" | "plant-1.24e" => Some(2 * (3u128.pow(7) - 2u128.pow(7))),
            "plant-1.24f" => Some(992),
            _ => None,
        };
        if let Some(expected) = expected {
            assert_eq!(segments, expected, "{name}");
        }
        names.push(name);
    }
    names.sort();
    for required in [
        "koch-1.9a",
        "koch-1.9b",
        "koch-1.9c",
        "koch-1.9d",
        "koch-1.9e",
        "koch-1.9f",
        "dragon",
        "sierpinski-gasket",
        "plant-1.24a",
        "plant-1.24b",
        "plant-1.24c",
        "plant-1.24d",
        "plant-1.24e",
        "plant-1.24f",
        "stochastic-1.27",
        "bush-1.25",
        "monopodial-tree-2.6a",
    ] {
        assert!(names.iter().any(|n| n == required), "missing {required}");
    }
}
