//! The grammar text format, context matching, parametric evaluation, the three derivation
//! paths (eager, step by step, lazy) and every kind of bad input.

use fractal_lsys::{
    DEFAULT_ANGLE, Error, LSystem, Limits, MAX_EXPR_DEPTH, MAX_FORMAL_PARAMS, MAX_GRAMMAR_BYTES,
    MAX_MODULE_PARAMS, MAX_PRODUCTIONS, Position, Word,
};

fn parse(text: &str) -> LSystem {
    LSystem::parse(text).unwrap_or_else(|e| panic!("{text:?}: {e}"))
}

fn derived(text: &str, n: u32) -> String {
    parse(text).derive(n).expect("derives").to_string()
}

fn error(text: &str) -> Error {
    match LSystem::parse(text) {
        Ok(_) => panic!("{text:?} parsed"),
        Err(e) => e,
    }
}

fn message(text: &str) -> String {
    error(text).to_string()
}

/// The lazy stream collected into a word.
fn streamed(sys: &LSystem, n: u32) -> Result<Word, Error> {
    let mut symbols = Vec::new();
    let mut ends = Vec::new();
    let mut params = Vec::new();
    for m in sys.symbols(n)? {
        let m = m?;
        symbols.push(m.symbol);
        params.extend_from_slice(m.params());
        ends.push(params.len() as u32);
    }
    if params.is_empty() {
        ends.clear();
    }
    Ok(Word::from_parts(symbols, ends, params).expect("parts fit"))
}

fn constant(expr: &str) -> f64 {
    parse(&format!("define: x = {expr}\naxiom: F"))
        .constant("x")
        .expect("defined")
}

// ---------------------------------------------------------------------------------------
// The format

#[test]
fn directives_and_their_aliases() {
    let sys = parse(
        "# a comment
name: Koch island    # a trailing comment
iterations: 3
delta: 45
#ignore +-
ignore: F G
#define R 1.5
define: S = R * 2
seed: 42
draw: F G
move: f g
axiom: F
p1: F -> FF",
    );
    assert_eq!(sys.name(), Some("Koch island"));
    assert_eq!(sys.iterations(), Some(3));
    assert_eq!(sys.angle(), 45.0);
    assert_eq!(sys.ignore(), &['+', '-', 'F', 'G']);
    assert_eq!(sys.constant("R"), Some(1.5));
    assert_eq!(sys.constant("S"), Some(3.0));
    assert_eq!(sys.constant("T"), None);
    assert_eq!(
        sys.constants().collect::<Vec<_>>(),
        [("R", 1.5), ("S", 3.0)]
    );
    assert_eq!(sys.seed(), 42);
    assert_eq!(sys.draw_symbols(), &['F', 'G']);
    assert_eq!(sys.move_symbols(), &['f', 'g']);
    assert_eq!(sys.axiom().to_string(), "F");
    assert_eq!(sys.production_count(), 1);
    assert_eq!(sys.clone().with_seed(7).seed(), 7);

    let other = parse("n: 2\nδ: 360 / 7\nω: F\nF → F+F");
    assert_eq!(other.angle(), 360.0 / 7.0);
    assert_eq!(other.iterations(), Some(2));
    let third = parse("angle: 30\n#ignore: F\nω: F");
    assert_eq!(third.angle(), 30.0);
    assert_eq!(third.ignore(), &['F']);
}

#[test]
fn defaults() {
    let sys = parse("axiom: F");
    assert_eq!(sys.angle(), DEFAULT_ANGLE);
    assert_eq!(DEFAULT_ANGLE, 90.0);
    assert_eq!(sys.iterations(), None);
    assert_eq!(sys.name(), None);
    assert_eq!(sys.seed(), 0);
    assert_eq!(sys.draw_symbols(), &['F']);
    assert_eq!(sys.move_symbols(), &['f']);
    assert!(sys.ignore().is_empty());
    assert_eq!(sys.production_count(), 0);
    // No productions: every step is the identity.
    assert_eq!(sys.derive(5).unwrap().to_string(), "F");
}

#[test]
fn from_str_is_parse() {
    let sys: LSystem = "axiom: A\nA -> AB".parse().unwrap();
    assert_eq!(sys.derive(2).unwrap().to_string(), "ABB");
}

#[test]
fn labels_arrows_whitespace_and_unicode() {
    // `→` and `->`, labels, whitespace inside successors and axioms ignored, U+2212 minus,
    // U+2227 wedge and U+2019 apostrophe read as ASCII.
    let a = derived("ω: F − F\np12: F → F [ + F ] ∧’", 1);
    let b = derived("axiom: F-F\nF -> F[+F]^'", 1);
    assert_eq!(a, b);
    assert_eq!(a, "F[+F]^'-F[+F]^'");
    // CRLF line ends and a byte order mark.
    assert_eq!(derived("\u{feff}axiom: A\r\nA -> AB\r\n", 1), "AB");
    // Blank and comment-only lines.
    assert_eq!(
        derived("\n\n   # only a comment\naxiom: A\n\nA -> B # no C\n", 1),
        "B"
    );
}

#[test]
fn angle_brackets_are_symbols_outside_predecessors() {
    // In axioms and successors `<` and `>` are ordinary symbols.
    assert_eq!(derived("axiom: <F>\nF -> >F<", 1), "<>F<>");
}

#[test]
fn constants_see_earlier_constants_and_productions_see_all() {
    let sys = parse(
        "define: a = 2
define: b = a ^ 3
axiom: A(b)
A(x) : x > c -> A(x - c)
define: c = 3",
    );
    assert_eq!(sys.constant("b"), Some(8.0));
    assert_eq!(sys.derive(1).unwrap().to_string(), "A(5)");
    assert_eq!(sys.derive(2).unwrap().to_string(), "A(2)");
    assert_eq!(sys.derive(3).unwrap().to_string(), "A(2)");
    // A constant used before it is defined by another constant is unknown.
    assert!(matches!(
        error("define: b = a\ndefine: a = 1\naxiom: F"),
        Error::Grammar {
            position: Position {
                line: 1,
                column: 13
            },
            ..
        }
    ));
}

#[test]
fn expressions() {
    assert_eq!(constant("1 + 2 * 3"), 7.0);
    assert_eq!(constant("(1 + 2) * 3"), 9.0);
    assert_eq!(constant("2 ^ 3 ^ 2"), 512.0);
    assert_eq!(constant("-2 ^ 2"), -4.0);
    assert_eq!(constant("2 ^ -1"), 0.5);
    assert_eq!(constant("7 - 2 - 1"), 4.0);
    assert_eq!(constant("8 / 2 / 2"), 2.0);
    assert_eq!(constant(".5 + 2.5E2"), 250.5);
    assert!((constant("1e-3 * 1000") - 1.0).abs() < 1e-15);
    assert_eq!(constant("3 > 2"), 1.0);
    assert_eq!(constant("3 < 2"), 0.0);
    assert_eq!(constant("2 <= 2 && 2 >= 3"), 0.0);
    assert_eq!(constant("2 == 2 || 0"), 1.0);
    assert_eq!(constant("1 != 1"), 0.0);
    assert_eq!(constant("!0 + !5"), 1.0);
    assert_eq!(constant("2 ≤ 3"), 1.0);
    assert_eq!(constant("2 ≥ 3"), 0.0);
    assert_eq!(constant("2 ≠ 3"), 1.0);
    assert_eq!(constant("1 + 2 > 2 * 1"), 1.0);
    assert_eq!(constant("pi"), std::f64::consts::PI);
    let x = 0.7f64;
    let cases: [(&str, f64); 19] = [
        ("sin(0.7)", x.sin()),
        ("cos(0.7)", x.cos()),
        ("tan(0.7)", x.tan()),
        ("asin(0.7)", x.asin()),
        ("acos(0.7)", x.acos()),
        ("atan(0.7)", x.atan()),
        ("atan2(0.7, -2)", x.atan2(-2.0)),
        ("sqrt(0.7)", x.sqrt()),
        ("exp(0.7)", x.exp()),
        ("ln(0.7)", x.ln()),
        ("log10(0.7)", x.log10()),
        ("floor(-0.7)", -1.0),
        ("ceil(-0.7)", 0.0),
        ("round(2.5)", 3.0),
        ("abs(-0.7)", 0.7),
        ("min(0.7, 2)", 0.7),
        ("max(0.7, 2)", 2.0),
        ("pow(2, 10)", 1024.0),
        ("sign(-0.7) + 10 * sign(0) + 100 * sign(3)", 99.0),
    ];
    for (expr, value) in cases {
        assert_eq!(constant(expr), value, "{expr}");
    }
    // Nesting up to the limit is fine.
    let depth = MAX_EXPR_DEPTH - 1;
    let nested = format!("{}1{}", "(".repeat(depth), ")".repeat(depth));
    assert_eq!(constant(&nested), 1.0);
}

#[test]
fn parametric_conditions_apply_the_first_production_that_holds() {
    let text = "axiom: A(0)A(5)A(10)
A(x) : x > 8 -> C
A(x) : x > 3 -> B
A(x) -> D(x + 1)";
    assert_eq!(derived(text, 1), "D(1)BC");
    // The star of cpfg means no condition.
    assert_eq!(derived("axiom: A(1)\nA(x) : * -> A(x+1)", 3), "A(4)");
    // Formal parameters shadow constants.
    assert_eq!(
        derived("define: x = 100\naxiom: A(1)\nA(x) -> A(x+x)", 2),
        "A(4)"
    );
}

#[test]
fn a_module_matches_only_with_as_many_parameters_as_formal_parameters() {
    let text = "axiom: A A(1) A(1,2)\nA(x) -> B(x)";
    assert_eq!(derived(text, 1), "AB(1)A(1,2)");
    let text = "axiom: A A(1)\nA -> B";
    assert_eq!(derived(text, 1), "BA(1)");
}

#[test]
fn empty_successors_erase() {
    assert_eq!(derived("axiom: ABA\nB ->", 1), "AA");
    assert_eq!(derived("axiom: AB\nA -> AB\nB ->", 3), "AB");
}

// ---------------------------------------------------------------------------------------
// Context matching (ABOP §1.8)

/// The example word of ABOP §1.8: the module S with a left context BC and a right context
/// G[H]M.
const TREE: &str = "ABC[DE][SG[HI[JK]L]MNO]";

fn rewrites_s(lhs: &str) -> bool {
    let out = derived(&format!("axiom: {TREE}\n{lhs} -> X"), 1);
    match out.as_str() {
        "ABC[DE][XG[HI[JK]L]MNO]" => true,
        TREE => false,
        other => panic!("{lhs}: {other}"),
    }
}

#[test]
fn left_context_skips_branches_and_moves_to_the_parent() {
    assert!(rewrites_s("BC < S"));
    assert!(rewrites_s("C < S"));
    assert!(rewrites_s("ABC < S"));
    // D and E are in a sibling branch, not on the path to the root.
    assert!(!rewrites_s("E < S"));
    assert!(!rewrites_s("DE < S"));
    assert!(!rewrites_s("B < S"));
    // G is the parent of the branch [HI[JK]L]; M's left context skips that branch.
    assert_eq!(
        derived(&format!("axiom: {TREE}\nG < H -> X"), 1),
        "ABC[DE][SG[XI[JK]L]MNO]"
    );
    assert_eq!(
        derived(&format!("axiom: {TREE}\nG < M -> X"), 1),
        "ABC[DE][SG[HI[JK]L]XNO]"
    );
    assert_eq!(derived(&format!("axiom: {TREE}\nL < M -> X"), 1), TREE);
    assert_eq!(
        derived(&format!("axiom: {TREE}\nI < J -> X"), 1),
        "ABC[DE][SG[HI[XK]L]MNO]"
    );
}

#[test]
fn right_context_skips_lateral_branches_and_may_descend() {
    assert!(rewrites_s("S > G[H]M"));
    assert!(rewrites_s("BC < S > G[H]M"));
    assert!(rewrites_s("S > G"));
    // The lateral branch [HI[JK]L] is skipped when the pattern does not ask for it.
    assert!(rewrites_s("S > GM"));
    assert!(rewrites_s("S > GMNO"));
    assert!(rewrites_s("S > G[HI]M"));
    assert!(rewrites_s("S > G[HI[JK]]M"));
    assert!(rewrites_s("S > G[HI[JK]L]MN"));
    // H is inside the branch, not after G on the same axis.
    assert!(!rewrites_s("S > GH"));
    // The branch of S ends after O.
    assert!(!rewrites_s("S > GMNOX"));
    assert!(!rewrites_s("S > G[X]M"));
    // At the end of a branch there is no right context.
    assert_eq!(derived("axiom: [A]B\nA > B -> X", 1), "[A]B");
    assert_eq!(derived("axiom: A[C]B\nA > B -> X", 1), "X[C]B");
}

#[test]
fn ignored_symbols_are_skipped_in_contexts() {
    let with = "#ignore: +-\naxiom: F+F-F\nF < F -> G";
    let without = "axiom: F+F-F\nF < F -> G";
    assert_eq!(derived(with, 1), "F+G-G");
    assert_eq!(derived(without, 1), "F+F-F");
    let right = "ignore: + -\naxiom: A+-B\nA > B -> X";
    assert_eq!(derived(right, 1), "X+-B");
}

#[test]
fn context_sensitive_productions_take_precedence() {
    // ABOP: a context-sensitive production applies before a context-free one, wherever
    // they are in the text.
    for text in [
        "axiom: abb\na < b -> c\nb -> d",
        "axiom: abb\nb -> d\na < b -> c",
    ] {
        assert_eq!(derived(text, 1), "acd", "{text}");
    }
}

#[test]
fn contexts_bind_parameters() {
    let text = "axiom: A(5)B(1)C(6) A(5)B(1)C(5)
A(x) < B(y) > C(z) : x + z > 10 -> B(x+y)";
    assert_eq!(derived(text, 1), "A(5)B(6)C(6)A(5)B(1)C(5)");
    // A context module with parameters matches only with as many parameters.
    assert_eq!(derived("axiom: A B\nA(x) < B -> C", 1), "AB");
}

#[test]
fn stochastic_contexts_and_conditions() {
    let sys = parse(
        "seed: 3
axiom: aaaa
a < a (0.5) -> b
a < a (0.5) -> c",
    );
    assert!(sys.kind().stochastic && sys.kind().context_sensitive);
    let w = sys.derive(1).unwrap().to_string();
    assert!(w.starts_with('a'), "{w}");
    assert!(w[1..].chars().all(|c| c == 'b' || c == 'c'), "{w}");
}

// ---------------------------------------------------------------------------------------
// Kinds

#[test]
fn kinds() {
    let k = parse("axiom: F\nF -> F[+F]F").kind();
    assert!(k.is_d0l() && k.bracketed && k.is_deterministic());
    let k = parse("axiom: F\nF (0.5) -> FF\nF (0.5) -> F").kind();
    assert!(k.stochastic && !k.is_d0l() && !k.is_deterministic());
    let k = parse("axiom: ab\na < b -> a").kind();
    assert!(k.context_sensitive && !k.parametric && !k.bracketed);
    let k = parse("axiom: A(1)").kind();
    assert!(k.parametric && !k.is_d0l());
    let k = parse("axiom: A\nA : 1 > 0 -> B").kind();
    assert!(k.parametric, "a condition makes a system parametric");
}

// ---------------------------------------------------------------------------------------
// Derivation paths

const STOCHASTIC: &str =
    "axiom: F\nF (0.33) -> F[+F]F[-F]F\nF (0.33) -> F[+F]F\nF (0.34) -> F[-F]F";
const PARAMETRIC: &str = "axiom: A(1,10)
A(l,w) -> !(w)F(l)[&(45)B(l*0.6,w*0.707)]/(137.5)A(l*0.9,w*0.707)
B(l,w) -> !(w)F(l)[-(45)$C(l*0.6,w*0.707)]C(l*0.9,w*0.707)
C(l,w) -> !(w)F(l)[+(45)$B(l*0.6,w*0.707)]B(l*0.9,w*0.707)";
const STOCHASTIC_PARAMETRIC: &str = "axiom: A(1)
A(x) : x < 50 (0.3) -> A(x*2)[B(x)]
A(x) : x < 50 (0.7) -> A(x+1)B(-x)
A(x) : x >= 50 -> C(x)
B(y) (0.5) -> B(y/2)
B(y) (0.5) -> BB";
const CONTEXT: &str = "axiom: baaaa[aa]aa\nb < a -> b\nb -> a";
const KOCH: &str = "axiom: F-F-F-F\nF -> FF-F-F-F-F-F+F";
const NON_ASCII: &str = "axiom: Δ-é\nΔ -> Δé+Δ\né -> Δ";

#[test]
fn eager_lazy_and_stepwise_derivations_agree() {
    for (text, n) in [
        (STOCHASTIC, 6),
        (PARAMETRIC, 7),
        (STOCHASTIC_PARAMETRIC, 9),
        (CONTEXT, 5),
        (KOCH, 3),
        (NON_ASCII, 6),
    ] {
        for seed in [0u64, 1, 99] {
            let sys = parse(text).with_seed(seed);
            let steps: Vec<Word> = sys
                .derivation()
                .take(n as usize + 1)
                .collect::<Result<_, _>>()
                .unwrap();
            for k in 0..=n {
                let eager = sys.derive(k).unwrap();
                assert_eq!(streamed(&sys, k).unwrap(), eager, "{text} n = {k}");
                assert_eq!(steps[k as usize], eager, "{text} n = {k}");
                let mut into = Word::from_symbols("stale contents");
                sys.derive_into(k, &mut into, &Limits::default()).unwrap();
                assert_eq!(into, eager, "{text} n = {k}");
            }
        }
    }
}

/// D0L productions: a predecessor and its successor.
type Rules<'a> = &'a [(char, &'a str)];

/// D0L rewriting by its definition: every symbol replaced by its successor at once.
fn rewritten(axiom: &str, rules: Rules<'_>, n: u32) -> String {
    let mut word = axiom.to_string();
    for _ in 0..n {
        word = word
            .chars()
            .map(|c| {
                rules
                    .iter()
                    .find(|r| r.0 == c)
                    .map_or(c.to_string(), |r| r.1.to_string())
            })
            .collect();
    }
    word
}

#[test]
fn d0l_words_are_bytes_for_ascii_grammars_and_chars_otherwise() {
    // Successors longer than one block copy (16 bytes, 8 chars), symbols without
    // productions, and Unicode symbols in the successors only (an ASCII axiom rewritten by
    // a table of chars) or in the axiom too. The oracle is the definition: every symbol
    // replaced by its successor, n times.
    let cases: [(&str, Rules<'_>, bool); 4] = [
        (
            "A",
            &[('A', "AB-CDEFGHIJKLMNOPQRSTUVWXYZ+A"), ('B', "BA")],
            true,
        ),
        ("F-F", &[('F', "F[+F]F\u{3a9}F")], false),
        (
            "\u{394}x",
            &[('\u{394}', "\u{394}x\u{394}"), ('x', "[\u{e9}]")],
            false,
        ),
        ("X", &[('X', "F[+X]F[-X]+X"), ('F', "FF")], true),
    ];
    for (axiom, rules, ascii) in cases {
        let mut text = format!("axiom: {axiom}\n");
        for (pred, succ) in rules {
            text.push_str(&format!("{pred} -> {succ}\n"));
        }
        let sys = parse(&text);
        assert!(sys.kind().is_d0l(), "{text}");
        let mut into = Word::from_symbols("stale \u{2212} contents");
        // Up to 9 steps: single steps and the tables of several steps at once, in every
        // mix (n mod k single steps first).
        let steps: Vec<Word> = sys.derivation().take(10).collect::<Result<_, _>>().unwrap();
        for n in 0..10 {
            let expected = rewritten(axiom, rules, n);
            let word = sys.derive(n).unwrap();
            assert_eq!(word.to_string(), expected, "{text} n = {n}");
            assert_eq!(word.len(), expected.chars().count());
            assert_eq!(word.chars().collect::<String>(), expected);
            assert_eq!(word.as_ascii().is_some(), ascii, "{text} n = {n}");
            assert_eq!(steps[n as usize], word, "{text} n = {n}");
            assert_eq!(streamed(&sys, n).unwrap(), word, "{text} n = {n}");
            sys.derive_into(n, &mut into, &Limits::default()).unwrap();
            assert_eq!(into, word, "{text} n = {n}");
        }
    }
}

#[test]
fn stochastic_derivations_are_reproducible_and_depend_on_the_seed() {
    let sys = parse(STOCHASTIC);
    let a = sys.derive(6).unwrap();
    assert_eq!(a, parse(STOCHASTIC).derive(6).unwrap());
    let seeded = parse(&format!("seed: 5\n{STOCHASTIC}"));
    assert_eq!(
        seeded.derive(6).unwrap(),
        sys.clone().with_seed(5).derive(6).unwrap()
    );
    let words: Vec<Word> = (0..8)
        .map(|s| sys.clone().with_seed(s).derive(6).unwrap())
        .collect();
    let distinct = words
        .iter()
        .enumerate()
        .filter(|(i, w)| words[..*i].iter().all(|v| v != *w))
        .count();
    assert!(distinct >= 7, "{distinct} distinct words from 8 seeds");
}

#[test]
fn derive_into_reuses_the_word_across_sizes() {
    let sys = parse(KOCH);
    let mut word = Word::new();
    for n in [4, 1, 3, 0, 4, 2] {
        sys.derive_into(n, &mut word, &Limits::default()).unwrap();
        assert_eq!(word, sys.derive(n).unwrap(), "n = {n}");
    }
    // On error the word is left as it was.
    let before = word.clone();
    let small = Limits {
        max_modules: 100,
        ..Limits::default()
    };
    assert!(sys.derive_into(4, &mut word, &small).is_err());
    assert_eq!(word, before);
}

#[test]
fn streaming_a_word_too_large_to_store() {
    // 4 · 8^12 ≈ 2.7e11 segments: only the first few are taken, in O(n) memory.
    let sys = parse(KOCH);
    let head: String = sys
        .symbols(12)
        .unwrap()
        .take(30)
        .map(|m| m.map(|m| m.symbol))
        .collect::<Result<_, _>>()
        .unwrap();
    let word3 = sys.derive(3).unwrap().to_string();
    // Word 12 starts like word 3 does, since F's successor starts with F.
    let common = "FF-F-F-F-F-F+F";
    assert!(head.starts_with(common) && word3.starts_with(common));
    assert!(sys.derive(12).is_err(), "too large to store");
}

#[test]
fn derivation_iterator_ends_after_an_error() {
    let sys = parse("axiom: F\nF -> FF");
    let small = Limits {
        max_modules: 64,
        ..Limits::default()
    };
    let items: Vec<Result<Word, Error>> = sys.derivation_with(small).take(20).collect();
    assert_eq!(items.len(), 8, "words 0..=6 then the error");
    for (k, item) in items[..7].iter().enumerate() {
        assert_eq!(item.as_ref().unwrap().len(), 1 << k);
    }
    assert!(matches!(
        items[7],
        Err(Error::LimitExceeded {
            limit: 64,
            requested: 128,
            ..
        })
    ));
}

// ---------------------------------------------------------------------------------------
// Limits

#[test]
fn d0l_growth_is_refused_before_allocating() {
    let sys = parse("axiom: F\nF -> FF");
    // 2^29 modules exceed the default 2^28; found from the symbol counts, before any
    // rewriting.
    assert_eq!(
        sys.derive(1000).unwrap_err(),
        Error::LimitExceeded {
            what: "derived word (modules)",
            limit: 1 << 28,
            requested: 1 << 29,
        }
    );
    let small = Limits {
        max_modules: 1000,
        ..Limits::default()
    };
    assert_eq!(sys.derive_with(9, &small).unwrap().len(), 512);
    assert!(matches!(
        sys.derive_with(10, &small),
        Err(Error::LimitExceeded {
            limit: 1000,
            requested: 1024,
            ..
        })
    ));
    // A symbol takes a byte for an ASCII alphabet and four (a `char`) otherwise, and a
    // word a block of padding more: 16 bytes, or 8 chars. Word 10 has 1024 symbols, so
    // alone it takes 1040 bytes as bytes and 4128 as chars.
    let bytes = Limits {
        max_bytes: 1039,
        ..Limits::default()
    };
    assert_eq!(
        sys.derive_with(10, &bytes).unwrap_err(),
        Error::LimitExceeded {
            what: "derived word (bytes)",
            limit: 1039,
            requested: 1024 + 16,
        }
    );
    // The derivation buffer holds word 10 and one earlier word, each with its padding:
    // never more than word 10 and word 9.
    let two = Limits {
        max_bytes: 1024 + 512 + 2 * 16,
        ..Limits::default()
    };
    assert_eq!(sys.derive_with(10, &two).unwrap().len(), 1024);
    let unicode = parse("axiom: F\nF -> FF\nG -> \u{e9}");
    let bytes = Limits {
        max_bytes: 4127,
        ..Limits::default()
    };
    assert_eq!(
        unicode.derive_with(10, &bytes).unwrap_err(),
        Error::LimitExceeded {
            what: "derived word (bytes)",
            limit: 4127,
            requested: (1024 + 8) * 4,
        }
    );
    let two = Limits {
        max_bytes: (1024 + 512 + 2 * 8) * 4,
        ..Limits::default()
    };
    assert_eq!(unicode.derive_with(10, &two).unwrap().len(), 1024);
    // The axiom itself counts.
    let none = Limits {
        max_modules: 0,
        ..Limits::default()
    };
    assert!(sys.derive_with(0, &none).is_err());
}

#[test]
fn general_growth_is_refused() {
    let limits = Limits {
        max_modules: 10_000,
        ..Limits::default()
    };
    for text in [
        "axiom: A(1)\nA(x) -> A(x)A(x+1)",
        "axiom: F\nF (0.5) -> FF\nF (0.5) -> FFF",
        "axiom: aF\na < F -> FF\nF -> FF",
    ] {
        let sys = parse(text);
        match sys.derive_with(40, &limits) {
            Err(Error::LimitExceeded {
                limit: 10_000,
                requested,
                ..
            }) => {
                assert!(requested > 10_000, "{text}");
            }
            other => panic!("{text}: {other:?}"),
        }
        let bytes = Limits {
            max_bytes: 1 << 16,
            ..Limits::default()
        };
        assert!(
            matches!(
                sys.derive_with(40, &bytes),
                Err(Error::LimitExceeded { .. })
            ),
            "{text}"
        );
    }
}

#[test]
fn steps_are_limited() {
    let sys = parse("axiom: F");
    let limits = Limits {
        max_steps: 10,
        ..Limits::default()
    };
    assert!(sys.derive_with(10, &limits).is_ok());
    let expected = Error::LimitExceeded {
        what: "derivation steps",
        limit: 10,
        requested: 11,
    };
    assert_eq!(sys.derive_with(11, &limits).unwrap_err(), expected);
    assert_eq!(sys.symbols_with(11, &limits).err(), Some(expected.clone()));
    let mut w = Word::new();
    assert_eq!(sys.derive_into(11, &mut w, &limits).unwrap_err(), expected);
    assert!(sys.derive(u32::MAX).is_err());
    let walked = sys.derivation_with(limits).take(20).count();
    assert_eq!(walked, 12, "words 0..=10, then the error");
}

#[test]
fn context_sensitive_streams_derive_eagerly_within_the_limits() {
    let sys = parse("axiom: aF\na < F -> FF\nF -> FF");
    let small = Limits {
        max_modules: 100,
        ..Limits::default()
    };
    assert!(sys.symbols_with(6, &small).is_ok(), "word 5 has 33 modules");
    assert!(matches!(
        sys.symbols_with(9, &small).err(),
        Some(Error::LimitExceeded { .. })
    ));
}

// ---------------------------------------------------------------------------------------
// Bad input: each kind of error with its message

#[test]
fn parse_errors_say_where_and_what() {
    let cases: [(&str, &str); 14] = [
        (
            "axiom: F\nF FF",
            "line 2, column 3: expected `<`, `>`, `:`, a probability `(p)` or `->` after the predecessor, found another symbol",
        ),
        (
            "axiom: F\nF",
            "line 2, column 2: expected `<`, `>`, `:`, a probability `(p)` or `->`, found end of line",
        ),
        (
            "axiom: F\ncolour: red",
            "line 2, column 1: expected a key (`name`, `n`, `iterations`, `angle`, `delta`, `ignore`, `define`, `seed`, `draw`, `move`, `axiom`, `ω`) or a production, found `colour`",
        ),
        (
            "n: four\naxiom: F",
            "line 1, column 4: expected a number of derivation steps, found `f`",
        ),
        (
            "n: 99999999999\naxiom: F",
            "line 1, column 4: expected a number of derivation steps up to 4294967295, found a larger number",
        ),
        (
            "seed: -1\naxiom: F",
            "line 1, column 7: expected a seed (a whole number), found `-`",
        ),
        (
            "define: x = (1 + 2\naxiom: F",
            "line 1, column 19: expected `)`, found end of line",
        ),
        (
            "define: x = 1 +\naxiom: F",
            "line 1, column 16: expected a number, a name or `(`, found end of line",
        ),
        (
            "define: x = 1 2\naxiom: F",
            "line 1, column 15: expected end of line, found `2`",
        ),
        (
            "axiom:   ",
            "line 1, column 10: expected an axiom of at least one module, found end of line",
        ),
        (
            "axiom: F\nF -> F,F",
            "line 2, column 7: expected a symbol, found `,`",
        ),
        (
            "axiom: F\nF > -> G",
            "line 2, column 5: expected a right context after `>`, found `-`",
        ),
        (
            "axiom: F\n< F -> G",
            "line 2, column 1: expected a left context before `<`, found `<`",
        ),
        (
            "axiom: F\n-> G",
            "line 2, column 1: expected a predecessor symbol, found `-`",
        ),
    ];
    let more: [(&str, &str); 7] = [
        (
            "axiom: F\nF (0.5 -> G",
            "line 2, column 8: expected `)` after the probability, found `-`",
        ),
        (
            "define: x = sin + 1\naxiom: F",
            "line 1, column 17: expected `(` after the function `sin`, found `+`",
        ),
        (
            "axiom: A(1 2)",
            "line 1, column 12: expected `,` or `)`, found `2`",
        ),
        (
            "axiom: F\nA(x,1) -> F",
            "line 2, column 5: expected a formal parameter name, found `1`",
        ),
        (
            "define: x = .\naxiom: F",
            "line 1, column 13: expected a number, found `.`",
        ),
        (
            "ignore: (\naxiom: F",
            "line 1, column 9: expected a symbol, found `(`",
        ),
        (
            "axiom: F\nF : x > -> G",
            "line 2, column 5: unknown name `x`: not a formal parameter of the production, a constant or `pi`",
        ),
    ];
    for (text, expected) in more {
        assert_eq!(message(text), expected, "{text:?}");
    }
    for (text, expected) in cases {
        let e = error(text);
        assert!(matches!(e, Error::Parse { .. }), "{text:?}: {e:?}");
        assert_eq!(e.to_string(), expected, "{text:?}");
    }
}

#[test]
fn grammar_errors_say_where_and_what() {
    let cases: [(&str, &str); 22] = [
        (
            "axiom: A(1)\nA(x) -> A(y)",
            "line 2, column 11: unknown name `y`: not a formal parameter of the production, a constant or `pi`",
        ),
        (
            "define: x = foo(1)\naxiom: F",
            "line 1, column 13: unknown function `foo`",
        ),
        (
            "define: x = min(1)\naxiom: F",
            "line 1, column 13: the function `min` takes 2 arguments, got 1",
        ),
        (
            "define: x = sin(1, 2)\naxiom: F",
            "line 1, column 13: the function `sin` takes 1 argument, got 2",
        ),
        (
            "axiom: F\nF (0.5) -> F\nF (0.4) -> FF",
            "line 2, column 1: the probabilities of the productions of `F` with this left-hand side sum to 0.9, not 1",
        ),
        (
            "axiom: F\nF (1.5) -> F",
            "line 2, column 3: a probability must be between 0 and 1, got 1.5",
        ),
        (
            "axiom: F\nF (0.5) -> F\nF -> FF",
            "line 3, column 1: the productions of `F` with this left-hand side mix stochastic and deterministic ones (the other is at line 2, column 1): give each a probability, or keep a single deterministic one",
        ),
        (
            "axiom: F\nF -> F\nF -> FF",
            "line 3, column 1: a second production for `F` with the same left-hand side (the first is at line 2, column 1)",
        ),
        (
            "axiom: F\nF -> F]F",
            "line 2, column 7: unbalanced `]` in the successor: no `[` before it",
        ),
        (
            "axiom: F[+F",
            "line 1, column 9: unbalanced `[` in the axiom: it is never closed",
        ),
        (
            "axiom: F\nF -> [F[+F]",
            "line 2, column 6: unbalanced `[` in the successor: it is never closed",
        ),
        (
            "axiom: F\nF > [G -> F",
            "line 2, column 5: unbalanced `[` in the right context: it is never closed",
        ),
        (
            "axiom: F\nF > G] -> F",
            "line 2, column 6: unbalanced `]` in the right context: no `[` before it",
        ),
        (
            "axiom: F\n[ -> F",
            "line 2, column 1: brackets cannot be a predecessor or part of a left context",
        ),
        (
            "ignore: +\naxiom: F\n+ < F -> G",
            "line 3, column 1: the context symbol `+` is in the ignore list, so this context could never match",
        ),
        (
            "axiom: A(1,2)\nA(x,x) -> A",
            "line 2, column 5: the formal parameter `x` appears twice in this production",
        ),
        (
            "F -> FF",
            "line 1, column 8: the grammar has no axiom (`axiom:` or `ω:`)",
        ),
        ("axiom: F\nω: G", "line 2, column 1: a second `axiom` line"),
        (
            "n: 1\nn: 2\naxiom: F",
            "line 2, column 1: a second `n` line",
        ),
        (
            "define: a = 1\ndefine: a = 2\naxiom: F",
            "line 2, column 9: the constant `a` is defined twice",
        ),
        (
            "axiom: F\ndraw: [",
            "line 2, column 7: brackets cannot be in a symbol list",
        ),
        (
            "axiom: F\nF(0.5) -> F\nF(0.6) -> G",
            "line 2, column 1: the probabilities of the productions of `F` with this left-hand side sum to 1.1, not 1",
        ),
    ];
    for (text, expected) in cases {
        let e = error(text);
        assert!(matches!(e, Error::Grammar { .. }), "{text:?}: {e:?}");
        assert_eq!(e.to_string(), expected, "{text:?}");
    }
}

#[test]
fn probabilities_summing_to_one_within_the_tolerance_are_accepted() {
    let sys = parse("define: t = 1/3\naxiom: F\nF (t) -> A\nF (t) -> B\nF (t) -> C");
    assert!(matches!(
        sys.derive(1).unwrap().to_string().as_str(),
        "A" | "B" | "C"
    ));
    // Zero-probability members are never drawn.
    let sys = parse("axiom: FFFFFFFFFFFFFFFFFFFF\nF (0) -> A\nF (1) -> B");
    assert_eq!(sys.derive(1).unwrap().to_string(), "B".repeat(20));
}

#[test]
fn non_finite_values_are_errors() {
    // Constants.
    assert_eq!(
        message("define: big = 1e308 * 10\naxiom: F"),
        "line 1, column 15: the constant `big` must be finite, got inf"
    );
    assert_eq!(
        message("#define z sqrt(-1)\naxiom: F"),
        "line 1, column 11: the constant `z` must be finite, got NaN"
    );
    assert_eq!(
        message("angle: 1/0\naxiom: F"),
        "line 1, column 8: the angle must be finite, got inf"
    );
    // Arguments that are constant.
    assert_eq!(
        message("axiom: A(ln(0))"),
        "line 1, column 10: parameter 1 of `A` in the axiom is -inf, which is not finite"
    );
    assert_eq!(
        message("axiom: F\nF -> A(1/0)"),
        "line 2, column 8: parameter 1 of `A` in the successor is inf, which is not finite"
    );
    // Values produced during the derivation: an error naming the production.
    let sys = parse("axiom: A(1e200)\nn: 1\nA(x) -> A(x*x)");
    match sys.derive(1) {
        Err(Error::Eval { position, reason }) => {
            assert_eq!(position, Position { line: 3, column: 1 });
            assert!(
                reason.starts_with("parameter 1 of `A` in the successor evaluates to inf"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
    let sys = parse("axiom: A(0)\nA(x) -> B(1/x)");
    assert!(matches!(sys.derive(1), Err(Error::Eval { .. })));
    let e = parse("axiom: A(2)\nA(x) -> A(x-1)B(ln(x))")
        .derive(3)
        .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("in the production at line 2, column 1: parameter 1 of `B`"),
        "{e}"
    );
    // A condition that is not a number.
    let e = parse("axiom: A(-1)\nA(x) : sqrt(x) -> B")
        .derive(1)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "in the production at line 2, column 1: the condition of this production evaluates to NaN for `A` with parameters [-1.0]"
    );
    // The lazy stream reports the same error, then ends.
    let sys = parse("axiom: A(1e200)\nA(x) -> A(x*x)");
    let items: Vec<_> = sys.symbols(2).unwrap().collect();
    assert_eq!(items.len(), 1);
    assert!(matches!(items[0], Err(Error::Eval { .. })));
}

#[test]
fn size_limits_of_grammar_texts() {
    let big = "a".repeat(MAX_GRAMMAR_BYTES + 1);
    assert_eq!(
        error(&big),
        Error::LimitExceeded {
            what: "grammar text (bytes)",
            limit: MAX_GRAMMAR_BYTES as u64,
            requested: MAX_GRAMMAR_BYTES as u64 + 1,
        }
    );
    let mut many = String::from("axiom: F\n");
    for _ in 0..=MAX_PRODUCTIONS {
        many.push_str("F -> F\n");
    }
    assert!(matches!(
        error(&many),
        Error::LimitExceeded {
            what: "productions in a grammar",
            ..
        }
    ));
    let args = vec!["1"; MAX_MODULE_PARAMS + 1].join(",");
    assert!(
        message(&format!("axiom: A({args})")).ends_with("a module may have at most 16 parameters")
    );
    // More formal parameters in one production than MAX_FORMAL_PARAMS.
    let context: String = (0..MAX_FORMAL_PARAMS / 16 + 1)
        .map(|m| {
            let f: Vec<String> = (0..16).map(|k| format!("v{}", m * 16 + k)).collect();
            format!("B({})", f.join(","))
        })
        .collect();
    let text = format!("axiom: F\nF > {context} -> F");
    assert!(message(&text).ends_with("a production may have at most 256 formal parameters"));
    let formals: Vec<String> = (0..=MAX_MODULE_PARAMS).map(|k| format!("x{k}")).collect();
    let text = format!("axiom: F\nA({}) -> F", formals.join(","));
    assert!(message(&text).ends_with("a module may have at most 16 parameters"));
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    for depth in [MAX_EXPR_DEPTH + 1, 1000, 200_000] {
        let nested = format!(
            "define: x = {}1{}\naxiom: F",
            "(".repeat(depth),
            ")".repeat(depth)
        );
        let e = error(&nested);
        assert_eq!(
            e,
            Error::Parse {
                position: Position {
                    line: 1,
                    column: 13 + MAX_EXPR_DEPTH as u32
                },
                expected: format!("an expression nested at most {MAX_EXPR_DEPTH} deep"),
                found: "`(`".to_owned(),
            }
        );
        for chain in [
            format!("define: x = {}1\naxiom: F", "-".repeat(depth)),
            format!("define: x = {}1\naxiom: F", "!".repeat(depth)),
            format!("define: x = 1{}\naxiom: F", "^1".repeat(depth)),
            format!(
                "define: x = {}1{}\naxiom: F",
                "sin(".repeat(depth),
                ")".repeat(depth)
            ),
        ] {
            assert!(matches!(error(&chain), Error::Parse { .. }));
        }
    }
    // Deeply nested branches are data, not recursion.
    let branches = format!(
        "axiom: {}F{}\nF -> F[F]",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let sys = parse(&branches);
    // F -> F[F] -> F[F][F[F]]: 10 modules inside the 100 000 brackets.
    assert_eq!(sys.derive(2).unwrap().len(), 200_000 + 10);
}
