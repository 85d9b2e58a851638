//! L-system grammars in the notation of Prusinkiewicz & Lindenmayer, *The Algorithmic
//! Beauty of Plants* (ABOP), 1990, chapter 1: D0L systems (§1.2), bracketed systems (§1.6),
//! stochastic systems (§1.7), context-sensitive systems (§1.8) and parametric systems
//! (§1.10), parsed from a small text format and derived eagerly ([`LSystem::derive`]),
//! step by step ([`LSystem::derivation`]) or lazily ([`LSystem::symbols`]).
//!
#![doc = include_str!("grammar/format.md")]

mod buf;
mod constants;
mod context;
mod cursor;
mod d0l;
mod derivation;
mod engine;
mod expr;
mod kind;
mod limits;
mod parse;
mod rules;
mod symbols;

use core::str::FromStr;

pub use derivation::Derivation;
pub use kind::LSystemKind;
pub use limits::{
    DEFAULT_MAX_BYTES, DEFAULT_MAX_MODULES, DEFAULT_MAX_STEPS, Limits, MAX_EXPR_DEPTH,
    MAX_FORMAL_PARAMS, MAX_GRAMMAR_BYTES, MAX_MODULE_PARAMS, MAX_PRODUCTIONS,
};
pub use symbols::{ModuleBuf, Symbols};

use crate::error::Error;
use crate::word::{SymbolVec, Word};
use constants::Constants;
use context::Ignore;
use d0l::D0lTable;
use engine::Engine;
use rules::{Pat, Rules};

/// The turn angle δ of a grammar without an `angle:` line, in degrees.
pub const DEFAULT_ANGLE: f64 = 90.0;

/// A parsed and compiled L-system: axiom, productions and the settings of its grammar text
/// (the format is described below).
///
/// Parsing compiles everything a derivation needs (the successor table of a D0L system,
/// the grouped productions, the expression code), so deriving never re-parses.
///
/// ```
/// use fractal_lsys::LSystem;
///
/// // ABOP figure 1.9a: the quadratic Koch island.
/// let koch = LSystem::parse("n: 4\nangle: 90\naxiom: F-F-F-F\nF -> FF-F-F-F-F-F+F")?;
/// assert_eq!(koch.angle(), 90.0);
/// let word = koch.derive(koch.iterations().unwrap_or(0))?;
/// // Each F becomes 8 F's: 4 · 8⁴ segments.
/// assert_eq!(word.symbols().iter().filter(|&c| c == 'F').count(), 4 * 8usize.pow(4));
/// # Ok::<(), fractal_lsys::Error>(())
/// ```
///
#[doc = include_str!("grammar/format.md")]
#[derive(Clone, Debug)]
pub struct LSystem {
    name: Option<String>,
    iterations: Option<u32>,
    angle: f64,
    ignore: Vec<char>,
    draw: Vec<char>,
    moves: Vec<char>,
    seed: u64,
    constants: Constants,
    axiom: Word,
    kind: LSystemKind,
    rules: Rules,
    ignore_table: Ignore,
    d0l: Option<D0lTable>,
    /// Whether the axiom and every successor are ASCII, and so every derived word.
    ascii: bool,
}

/// Checks a number of derivation steps against `limits`.
fn check_steps(n: u32, limits: &Limits) -> Result<(), Error> {
    if n > limits.max_steps {
        return Err(Error::LimitExceeded {
            what: "derivation steps",
            limit: u64::from(limits.max_steps),
            requested: u64::from(n),
        });
    }
    Ok(())
}

/// A non-parametric word from its symbols.
fn plain_word(symbols: SymbolVec) -> Word {
    Word::from_symbol_vec(symbols)
}

/// Rewrites word number `step` once, by the D0L table or the general engine.
fn rewrite(
    engine: &mut Engine<'_>,
    word: &Word,
    step: u32,
    limits: &Limits,
) -> Result<Word, Error> {
    match &engine.sys.d0l {
        Some(table) => Ok(plain_word(table.rewrite(word.symbols(), limits)?)),
        None => engine.step(word, step, limits),
    }
}

impl LSystem {
    /// Parses and compiles a grammar text (see the format in [`LSystem`]).
    ///
    /// # Errors
    ///
    /// * [`Error::Parse`] where the text does not follow the format, with the line, the
    ///   column, what was expected and what was found.
    /// * [`Error::Grammar`] where it parses but makes no valid L-system: an unknown name, a
    ///   function with the wrong number of arguments, unbalanced brackets, a duplicate
    ///   definition or production, probabilities out of `[0, 1]` or not summing to 1, a
    ///   non-finite constant or argument, a missing axiom.
    /// * [`Error::LimitExceeded`] for a text longer than [`MAX_GRAMMAR_BYTES`] or with more
    ///   than [`MAX_PRODUCTIONS`] productions.
    ///
    /// ```
    /// use fractal_lsys::{Error, LSystem, Position};
    ///
    /// let err = LSystem::parse("axiom: F\nF -> F[+F").unwrap_err();
    /// assert_eq!(err.to_string(), "line 2, column 7: unbalanced `[` in the successor: it is never closed");
    /// assert!(matches!(err, Error::Grammar { position: Position { line: 2, column: 7 }, .. }));
    /// ```
    pub fn parse(text: &str) -> Result<Self, Error> {
        let p = parse::parse(text)?;
        let rules = Rules::build(p.productions)?;
        let mut kind = LSystemKind {
            parametric: p.axiom.is_parametric(),
            bracketed: p.axiom.symbols().contains('['),
            ..LSystemKind::default()
        };
        for prod in &rules.productions {
            kind.stochastic |= prod.probability.is_some();
            kind.context_sensitive |= prod.has_context();
            kind.parametric |= prod.arity > 0
                || prod.condition.is_some()
                || prod.successor_params > 0
                || prod
                    .left
                    .iter()
                    .chain(&prod.right)
                    .any(|pat| matches!(pat, Pat::Module { arity, .. } if *arity > 0));
            kind.bracketed |= prod.successor.iter().any(|m| m.symbol == '[');
        }
        let ascii = p.axiom.as_ascii().is_some()
            && rules
                .productions
                .iter()
                .all(|prod| prod.successor.iter().all(|m| m.symbol.is_ascii()));
        let d0l = kind
            .is_d0l()
            .then(|| D0lTable::new(&rules, p.axiom.symbols()));
        Ok(Self {
            name: p.name,
            iterations: p.iterations,
            angle: p.angle.unwrap_or(DEFAULT_ANGLE),
            ignore_table: Ignore::new(&p.ignore),
            ignore: p.ignore,
            draw: p.draw.unwrap_or_else(|| vec!['F']),
            moves: p.moves.unwrap_or_else(|| vec!['f']),
            seed: p.seed.unwrap_or(0),
            constants: p.constants,
            axiom: p.axiom,
            kind,
            rules,
            d0l,
            ascii,
        })
    }

    /// The axiom ω (word 0 of every derivation).
    pub fn axiom(&self) -> &Word {
        &self.axiom
    }

    /// The turn angle δ in degrees (`angle:`; [`DEFAULT_ANGLE`] when not given).
    pub fn angle(&self) -> f64 {
        self.angle
    }

    /// The default derivation length (`n:`), if the grammar gives one.
    pub fn iterations(&self) -> Option<u32> {
        self.iterations
    }

    /// The symbols skipped in context matching (`ignore:` / `#ignore`).
    pub fn ignore(&self) -> &[char] {
        &self.ignore
    }

    /// The symbols the turtle draws a segment for (`draw:`; `F` by default).
    pub fn draw_symbols(&self) -> &[char] {
        &self.draw
    }

    /// The symbols the turtle moves for without drawing (`move:`; `f` by default).
    pub fn move_symbols(&self) -> &[char] {
        &self.moves
    }

    /// The seed of the stochastic productions (`seed:`; 0 by default).
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The same system with another seed for its stochastic productions.
    ///
    /// ```
    /// use fractal_lsys::LSystem;
    ///
    /// let sys = LSystem::parse("axiom: F\nF (0.5) -> F[+F]F\nF (0.5) -> F[-F]F")?;
    /// assert_eq!(sys.seed(), 0);
    /// let other = sys.clone().with_seed(7);
    /// assert_eq!(other.seed(), 7);
    /// // The same seed gives the same word.
    /// assert_eq!(other.derive(4)?, sys.clone().with_seed(7).derive(4)?);
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The name of the system (`name:`), if given.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The value of the constant `name` (`define:` / `#define`).
    pub fn constant(&self, name: &str) -> Option<f64> {
        self.constants.get(name)
    }

    /// The constants in definition order.
    pub fn constants(&self) -> impl ExactSizeIterator<Item = (&str, f64)> + '_ {
        self.constants.list().iter().map(|(n, v)| (n.as_str(), *v))
    }

    /// The number of productions.
    pub fn production_count(&self) -> usize {
        self.rules.productions.len()
    }

    /// Which features of ABOP chapter 1 the system uses.
    pub fn kind(&self) -> LSystemKind {
        self.kind
    }

    /// Word `n` of the derivation from the axiom, within the default [`Limits`].
    ///
    /// # Errors
    ///
    /// As [`LSystem::derive_with`].
    pub fn derive(&self, n: u32) -> Result<Word, Error> {
        self.derive_with(n, &Limits::DEFAULT)
    }

    /// Word `n` of the derivation from the axiom, each word checked against `limits`
    /// before it is allocated.
    ///
    /// D0L systems are rewritten through per-symbol successor tables (of one step and, when
    /// the successors stay short, of several at once): the lengths of all words are
    /// computed first from the symbol counts (and checked), one buffer is allocated for the
    /// last word and the word its last step rewrites, and each step fills it with block
    /// copies. Other
    /// systems go through the general rewriter, which checks the limits before each
    /// successor is appended. To derive repeatedly without allocating, use
    /// [`LSystem::derive_into`].
    ///
    /// # Errors
    ///
    /// * [`Error::LimitExceeded`] when `n` exceeds `limits.max_steps` or a word would exceed
    ///   `limits.max_modules` or `limits.max_bytes` (for the D0L path `requested` is the
    ///   exact size of the word; for the general path it is the size reached when the limit
    ///   was hit).
    /// * [`Error::Eval`] when a condition or a successor parameter evaluates to a value that
    ///   is not finite.
    pub fn derive_with(&self, n: u32, limits: &Limits) -> Result<Word, Error> {
        check_steps(n, limits)?;
        if self.axiom.len() > limits.max_modules {
            return Err(Error::LimitExceeded {
                what: "derived word (modules)",
                limit: u64::try_from(limits.max_modules).unwrap_or(u64::MAX),
                requested: u64::try_from(self.axiom.len()).unwrap_or(u64::MAX),
            });
        }
        if let Some(table) = &self.d0l {
            let mut buf = SymbolVec::new(self.ascii);
            table.derive_into(n, &mut buf, limits)?;
            buf.shrink_to_fit();
            return Ok(plain_word(buf));
        }
        let mut engine = Engine::new(self);
        let mut word = self.axiom.clone();
        for step in 0..n {
            word = engine.step(&word, step, limits)?;
        }
        Ok(word)
    }

    /// Word `n` of the derivation, written into `out` (its previous contents are
    /// discarded). For a D0L system the memory of `out` is reused: deriving again and again
    /// into the same word allocates nothing once it is large enough, which also saves the
    /// cost of first touching fresh memory (page faults), the largest part of deriving a
    /// word of tens of millions of modules into new memory. For other systems this is
    /// `*out = self.derive_with(n, limits)?`.
    ///
    /// After a D0L derivation `out` keeps the capacity of the derivation buffer (the last
    /// word and the word its last step rewrote), so [`Word::heap_bytes`] is more than the
    /// word needs.
    ///
    /// ```
    /// use fractal_lsys::{LSystem, Limits, Word};
    ///
    /// let sierpinski = LSystem::parse("angle: 60\naxiom: R\nL -> R+L+R\nR -> L-R-L\ndraw: L R")?;
    /// let mut word = Word::new();
    /// for n in 0..8 {
    ///     sierpinski.derive_into(n, &mut word, &Limits::default())?;
    ///     // Each segment becomes three: 3ⁿ segments.
    ///     let segments = word.symbols().iter().filter(|&c| matches!(c, 'L' | 'R')).count();
    ///     assert_eq!(segments, 3usize.pow(n));
    /// }
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`LSystem::derive_with`]; `out` is unchanged on error.
    pub fn derive_into(&self, n: u32, out: &mut Word, limits: &Limits) -> Result<(), Error> {
        let Some(table) = &self.d0l else {
            *out = self.derive_with(n, limits)?;
            return Ok(());
        };
        check_steps(n, limits)?;
        let (mut buf, ends, params) = core::mem::take(out).into_storage();
        match table.derive_into(n, &mut buf, limits) {
            Ok(()) => {
                *out = plain_word(buf);
                Ok(())
            }
            Err(e) => {
                // The buffer is untouched on error: put the word back together.
                *out = Word::from_storage(buf, ends, params).unwrap_or_default();
                Err(e)
            }
        }
    }

    /// The words of the derivation, starting with the axiom, within the default
    /// [`Limits`] (see [`Derivation`]).
    pub fn derivation(&self) -> Derivation<'_> {
        Derivation::new(self, Limits::DEFAULT)
    }

    /// The words of the derivation within `limits`.
    pub fn derivation_with(&self, limits: Limits) -> Derivation<'_> {
        Derivation::new(self, limits)
    }

    /// The modules of word `n`, produced lazily (see [`Symbols`]), within the default
    /// [`Limits`].
    ///
    /// ```
    /// use fractal_lsys::LSystem;
    ///
    /// let koch = LSystem::parse("axiom: F-F-F-F\nF -> FF-F-F-F-F-F+F")?;
    /// // 4 · 8¹⁰ ≈ 4.3 billion segments: streamed, never stored.
    /// let first: String = koch
    ///     .symbols(10)?
    ///     .take(8)
    ///     .map(|m| m.map(|m| m.symbol))
    ///     .collect::<Result<_, _>>()?;
    /// // Word n starts with the successor of F, the successor of F, `-`, ...
    /// assert_eq!(first, "FF-F-F-F");
    /// # Ok::<(), fractal_lsys::Error>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`LSystem::symbols_with`].
    pub fn symbols(&self, n: u32) -> Result<Symbols<'_>, Error> {
        Symbols::new(self, n, &Limits::DEFAULT)
    }

    /// The modules of word `n`, produced lazily (see [`Symbols`]).
    ///
    /// # Errors
    ///
    /// [`Error::LimitExceeded`] when `n` exceeds `limits.max_steps`; for a
    /// context-sensitive system, the errors of deriving word `n − 1` eagerly
    /// ([`LSystem::derive_with`]).
    pub fn symbols_with(&self, n: u32, limits: &Limits) -> Result<Symbols<'_>, Error> {
        Symbols::new(self, n, limits)
    }
}

impl FromStr for LSystem {
    type Err = Error;

    /// As [`LSystem::parse`].
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s)
    }
}
